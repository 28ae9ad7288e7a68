// Quality regression: a short power-line flight, tracked by the real
// tracker, must be covered with one ID per line; the bounds are tight
// enough that the tracker without hibernation, or a wrong ground truth,
// fails them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/track_run.hpp"
#include "sim/evaluate.hpp"
#include "sim/sim_run.hpp"
#include "sim/vec2.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::sim {
namespace {

struct Bounds {
  static bool good(const Quality& q) {
    return q.coverage >= 0.9 && q.ids_per_true_line <= 1.34 && q.position_rmse_px <= 1.0 && q.angle_rmse_deg <= 1.0 &&
           q.spurious_fraction <= 0.05;
  }
};

class PowerlineQuality : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new pltrack::test::TempDir();
    SimRunOptions o;
    o.scenario = "powerline-flight";
    o.seed = 3;
    o.duration_s = 5.0;
    o.sets = {{"pause_prob", "1"}};  // every move ends in a pause
    o.events_path = tmp_->file("flight.bin");
    o.truth_path = tmp_->file("truth.csv");
    simulate_files(o);
    truth_ = new std::vector<TruthRow>(read_truth_csv(o.truth_path));
  }
  static void TearDownTestSuite() {
    delete truth_;
    delete tmp_;
  }
  static Quality track(bool hibernation) {
    TrackOptions t;
    t.input = tmp_->file("flight.bin");
    t.params.hibernation = hibernation;
    t.tracks_path = tmp_->file(hibernation ? "on.csv" : "off.csv");
    run_track(t);
    return evaluate(read_tracks_csv(t.tracks_path), *truth_, {});
  }
  static pltrack::test::TempDir* tmp_;
  static std::vector<TruthRow>* truth_;
};
pltrack::test::TempDir* PowerlineQuality::tmp_ = nullptr;
std::vector<TruthRow>* PowerlineQuality::truth_ = nullptr;

TEST_F(PowerlineQuality, WithHibernationEveryLineKeepsOneId) {
  const Quality q = track(true);
  EXPECT_TRUE(Bounds::good(q)) << q.json({});
  EXPECT_EQ(q.true_lines, 3u);
  EXPECT_GT(q.still_pairs, 50u);         // the flight has pauses ...
  EXPECT_GE(q.coverage_still, 0.9);      // ... through which the hibernated lines stay
  EXPECT_LE(q.id_switches, 1u);
}

TEST_F(PowerlineQuality, WithoutHibernationThePausesEndTheTracks) {
  const Quality q = track(false);
  EXPECT_FALSE(Bounds::good(q)) << q.json({});
  EXPECT_GT(q.ids_per_true_line, 1.34);  // new IDs after every pause
  EXPECT_LT(q.coverage_still, 0.5);
  EXPECT_GE(q.coverage_moving, 0.8);  // while moving it still tracks
}

TEST_F(PowerlineQuality, TruthRotatedByNinetyDegreesMatchesNothing) {
  TrackOptions t;
  t.input = tmp_->file("flight.bin");
  t.tracks_path = tmp_->file("rot.csv");
  run_track(t);
  std::vector<TruthRow> rotated = *truth_;
  for (TruthRow& r : rotated) r.theta = fold_angle(r.theta + M_PI / 2);
  const Quality q = evaluate(read_tracks_csv(t.tracks_path), rotated, {});
  EXPECT_FALSE(Bounds::good(q));
  EXPECT_LT(q.coverage, 0.05);
}

// The robust preset's gains, guarded on a seed the parameters were not
// tuned on (they were chosen on seeds 1-3): on a stream of sharp reversals
// the spec's tracker starts a new line (and ID) after nearly every turn,
// the robust one keeps one ID per line. Both presets run, so the test
// fails if the gain goes, and also if the stream stops being hard for the
// spec's tracker (then it would prove nothing).
class PresetQuality : public ::testing::Test {
 protected:
  // `sets`: parameters on top of the preset (to switch one extension off).
  // `scene`: the scenario's own parameters.
  static Quality run(const std::string& scenario, std::uint64_t seed, double seconds, const std::string& preset,
                     const std::vector<std::pair<std::string, std::string>>& sets = {},
                     const std::vector<std::pair<std::string, std::string>>& scene = {}) {
    pltrack::test::TempDir tmp;
    SimRunOptions o;
    o.scenario = scenario;
    o.seed = seed;
    o.duration_s = seconds;
    o.sets = scene;
    o.events_path = tmp.file("s.bin");
    o.truth_path = tmp.file("truth.csv");
    simulate_files(o);
    TrackOptions t;
    t.input = o.events_path;
    t.params = preset_params(preset);
    for (const auto& [name, value] : sets) set_param(t.params, name, value);
    t.tracks_path = tmp.file("tracks.csv");
    run_track(t);
    return evaluate(read_tracks_csv(t.tracks_path), read_truth_csv(o.truth_path), {});
  }
  // The same stream with the spec's preset and with the robust one.
  struct Presets {
    Quality paper, robust;
  };
  static Presets run_presets(const std::string& scenario, std::uint64_t seed, double seconds) {
    return {run(scenario, seed, seconds, "paper"), run(scenario, seed, seconds, "robust")};
  }
  // What the robust preset keeps on the hard streams: about one ID per
  // line, the lines covered, few spurious tracks, small errors (the
  // position error only where `position` is set).
  static void expect_robust_bounds(const Quality& robust, bool position = true) {
    EXPECT_LE(robust.ids_per_true_line, 1.5) << robust.json({});
    EXPECT_GE(robust.coverage, 0.9);
    EXPECT_LE(robust.spurious_fraction, 0.1);
    if (position) {
      EXPECT_LE(robust.position_rmse_px, 1.0);
    }
    EXPECT_LE(robust.angle_rmse_deg, 1.0);
  }
};

TEST_F(PresetQuality, ReversalsKeepOneIdPerLineWithTheRobustPreset) {
  const auto [paper, robust] = run_presets("reversal", 7, 4.0);
  EXPECT_EQ(robust.true_lines, 3u);
  EXPECT_GT(paper.ids_per_true_line, 4.0) << paper.json({});
  EXPECT_GT(paper.spurious_fraction, 0.2);
  expect_robust_bounds(robust);
  EXPECT_GE(robust.mean_lifetime_s, 3.0);
}

// The paper's closed loop: a drone holding cables 5 px wide in view swings
// across them, with sharp reversals. Each edge is a line of its own, 5 px
// from the other; at a turn the fit over 50 ms runs on past the turning
// point and onto the other edge, which takes the ID. The robust preset's
// stall rule (a line whose events stop stands at its newest ones) and the
// motion model's re-anchoring (after a sharp change of speed, the newest
// events say where the line goes) keep one ID per edge; each is needed.
TEST_F(PresetQuality, HoverKeepsOneIdPerEdgeOfAWideCableThroughItsReversals) {
  const std::vector<std::pair<std::string, std::string>> wide = {{"cable_width_px", "5"}};
  const Quality paper = run("hover", 7, 8.0, "paper", {}, wide);
  const Quality robust = run("hover", 7, 8.0, "robust", {}, wide);
  const Quality no_stall = run("hover", 7, 8.0, "robust", {{"stall_share", "0"}}, wide);
  const Quality no_reanchor = run("hover", 7, 8.0, "robust", {{"motion_reanchor_px", "0"}}, wide);
  EXPECT_EQ(robust.true_lines, 6u) << "two edges per cable";
  EXPECT_GT(paper.ids_per_true_line, 4.0) << paper.json({});
  expect_robust_bounds(robust);
  EXPECT_GE(robust.mean_lifetime_s, 3.0);
  EXPECT_GT(no_stall.ids_per_true_line, robust.ids_per_true_line + 0.5) << no_stall.json({});
  EXPECT_GT(no_reanchor.ids_per_true_line, robust.ids_per_true_line + 0.5) << no_reanchor.json({});
}

// At a turn the two edge lines of a 5 px cable run on past their edges for
// a few ms and their predicted midpoints come within the merge distance,
// while their events are still 5 px apart: the merge gave one line both
// edges and the other edge a new ID (here two, at 2.7 s). The robust
// preset's merge by evidence keeps them apart.
TEST_F(PresetQuality, HoverKeepsTheTwoEdgesOfAWideCableApartAtTheTurns) {
  const std::vector<std::pair<std::string, std::string>> wide = {{"cable_width_px", "5"}};
  const Quality robust = run("hover", 9, 3.0, "robust", {}, wide);
  const Quality by_prediction = run("hover", 9, 3.0, "robust", {{"line_merge_evidence_px", "0"}}, wide);
  EXPECT_EQ(robust.true_lines, 6u);
  EXPECT_EQ(robust.ids_per_true_line, 1.0) << robust.json({});
  expect_robust_bounds(robust);
  EXPECT_GT(by_prediction.ids_per_true_line, robust.ids_per_true_line + 0.5) << by_prediction.json({});
}

// The rope swings at up to 550 px/s and turns every 0.33 s: the spec's
// constant-velocity plane overshoots each turn and the rope gets a new ID;
// the motion model's acceleration term follows it through the turns.
TEST_F(PresetQuality, RopeYawKeepsOneIdThroughTheTurnsWithTheRobustPreset) {
  const auto [paper, robust] = run_presets("rope-yaw", 7, 4.0);
  EXPECT_GT(paper.ids_per_true_line, 3.0) << paper.json({});
  EXPECT_GT(paper.spurious_fraction, 0.2);
  expect_robust_bounds(robust);
}

// Under a 60 deg/s camera roll the plane fit (a fixed direction) lets the
// far parts of each line leave the 1.8 px band: the lines break into pieces
// that come and go. The motion model's rotation term keeps them whole.
TEST_F(PresetQuality, FastTurnKeepsEachLineWholeWithTheRobustPreset) {
  const auto [paper, robust] = run_presets("fast-turn", 7, 4.0);
  EXPECT_EQ(robust.true_lines, 3u);
  EXPECT_GT(paper.ids_per_true_line, 4.0) << paper.json({});
  EXPECT_GT(paper.spurious_fraction, 0.3);
  EXPECT_GT(paper.angle_rmse_deg, 1.5);
  expect_robust_bounds(robust);
}

// Texture that lines up by chance (a chain of blobs) no longer becomes a
// track: the robust preset's occupancy rule at initialization (measured
// with the flank rule off, which removes most of these too).
TEST_F(PresetQuality, TextureBlobsBecomeFewerTracksWithTheOccupancyRule) {
  // Also without the scene hibernation: with the flank rule off, texture
  // strokes become lines, make the scene's motion known (two wires alone
  // leave it unknown), and hibernate where it is slow across them instead
  // of being cut apart (spurious time 0.151 against 0.125 here).
  const Quality robust =
      run("texture-clutter", 8, 5.0, "robust", {{"clutter_max_flank", "0"}, {"hibernation_scene_density", "0"}});
  const Quality without = run("texture-clutter", 8, 5.0, "robust",
                              {{"clutter_max_flank", "0"}, {"hibernation_scene_density", "0"}, {"init_min_occupancy", "0"}});
  EXPECT_GE(robust.coverage, 0.9) << robust.json({});
  EXPECT_LT(robust.spurious_fraction, 0.5 * without.spurious_fraction) << without.json({});
}

// Continuous texture edges (which the occupancy rule keeps) lie among
// texture events on both sides; a line against the sky does not: the flank
// rule at initialization.
TEST_F(PresetQuality, TextureEdgesBecomeFewerTracksWithTheFlankRule) {
  const Quality robust = run("texture-clutter", 8, 5.0, "robust");
  const Quality without = run("texture-clutter", 8, 5.0, "robust", {{"clutter_max_flank", "0"}});
  EXPECT_GE(robust.coverage, 0.9) << robust.json({});
  EXPECT_LE(robust.spurious_fraction, 0.05);
  EXPECT_GT(without.spurious_fraction, 0.1) << without.json({});
  EXPECT_LT(robust.spurious_fraction, 0.5 * without.spurious_fraction);
}

// Texture strokes that pass the flank rule at initialization become lines
// that later hibernate and wake on the texture moving under them, again and
// again, for seconds. A hibernated line stands still, so the texture fires
// on both of its sides: the robust preset deletes it then
// (hibernated_max_flank). Seeds chosen among 21-40 (the rule's values were
// set on seeds 1-20) where it matters; each stream simulated once.
TEST_F(PresetQuality, TextureUnderAHibernatedLineEndsIt) {
  double with = 0, without = 0;
  for (const std::uint64_t seed : {24, 25}) {
    pltrack::test::TempDir tmp;
    SimRunOptions o;
    o.scenario = "texture-clutter";
    o.seed = seed;
    o.events_path = tmp.file("s.bin");
    o.truth_path = tmp.file("truth.csv");
    simulate_files(o);
    const std::vector<TruthRow> truth = read_truth_csv(o.truth_path);
    for (const bool rule : {true, false}) {
      TrackOptions t;
      t.input = o.events_path;
      t.params = preset_params("robust");
      if (!rule) set_param(t.params, "hibernated_max_flank", "0");
      t.tracks_path = tmp.file("tracks.csv");
      run_track(t);
      const Quality q = evaluate(read_tracks_csv(t.tracks_path), truth, {});
      EXPECT_GE(q.coverage, 0.98) << "seed " << seed << (rule ? "" : " without the rule") << ": " << q.json({});
      if (rule) {  // the rule reads counts of the sequential commit: the tbb backend gives the same bytes
        TrackOptions b = t;
        b.backend = "tbb";
        b.tracks_path = tmp.file("tracks-tbb.csv");
        run_track(b);
        EXPECT_EQ(pltrack::test::read_file(b.tracks_path), pltrack::test::read_file(t.tracks_path)) << "seed " << seed;
      }
      (rule ? with : without) += q.spurious_fraction / 2;
    }
  }
  // Measured when written: spurious track time 0.076 with the rule, 0.139 without.
  EXPECT_LT(with, 0.75 * without) << "with " << with << ", without " << without;
  EXPECT_LE(with, 0.1);
}

// The rope is 3 px wide: the 1.8 px line band holds one of its edges, and
// the track lay 1.2-1.3 px off the rope's centre line. The centre
// correction reports the middle between the line's events and the other
// edge's unmatched events beside it.
TEST_F(PresetQuality, RopeYawIsReportedAtItsCentreWithTheCentreCorrection) {
  const Quality robust = run("rope-yaw", 7, 4.0, "robust");
  const Quality without = run("rope-yaw", 7, 4.0, "robust", {{"centre_correction", "false"}});
  expect_robust_bounds(robust);
  EXPECT_LE(robust.position_rmse_px, 0.6);
  EXPECT_GT(without.position_rmse_px, 1.1) << without.json({});
}

// dense-64's extensions, each switched off in turn: the means over seeds 11-15 (5 s each; never used for choosing a
// parameter), each stream simulated once and tracked by every
// configuration (one test, so the streams are simulated once).
//  - Scene hibernation: an event camera sees a line only while it moves
//    across itself. At each turn of the wandering camera a segment's
//    events fade, and the spec's trim cut them apart and deleted the line
//    before its density (0.08 events per px) said to hibernate; when the
//    camera moved on, a new line formed. A line the scene's common motion
//    moves across itself slower than 30 px/s hibernates already below 0.4
//    events per px and is still there when its events come back.
//  - Scene hand-over: a segment lost for up to a few seconds while the
//    camera wanders on (it shrinks below the minimum length, or its line
//    slides onto a neighbour) comes back with a new ID unless the
//    hand-over knows where the scene's motion has carried it.
//  - Bridged crossings: crossing segments drop each other's events (§4);
//    the spec's trim then cuts a line at the crossing.
// (The initialization retries are off in robust, docs/quality.md says why.)
TEST_F(PresetQuality, DenseSegmentsGainFromEachOfTheirExtensions) {
  struct Config {
    const char* name;
    std::vector<std::pair<std::string, std::string>> sets;
    double coverage = 0, spurious = 0, ids = 0;
  };
  std::vector<Config> c = {{"robust", {}},
                           {"without scene hibernation", {{"hibernation_scene_density", "0"}}},
                           {"without scene hand-over", {{"handover_scene_motion", "false"}}},
                           {"without bridged crossings", {{"bridge_crossings", "false"}}}};
  constexpr int kFirst = 11, kSeeds = 5;
  for (int seed = kFirst; seed < kFirst + kSeeds; ++seed) {
    pltrack::test::TempDir tmp;
    SimRunOptions o;
    o.scenario = "dense-64";
    o.seed = static_cast<std::uint64_t>(seed);
    o.events_path = tmp.file("s.bin");
    o.truth_path = tmp.file("truth.csv");
    simulate_files(o);
    const std::vector<TruthRow> truth = read_truth_csv(o.truth_path);
    for (Config& k : c) {
      TrackOptions t;
      t.input = o.events_path;
      t.params = preset_params("robust");
      for (const auto& [name, value] : k.sets) set_param(t.params, name, value);
      t.tracks_path = tmp.file("tracks.csv");
      run_track(t);
      const Quality q = evaluate(read_tracks_csv(t.tracks_path), truth, {});
      k.coverage += q.coverage / kSeeds;
      k.spurious += q.spurious_fraction / kSeeds;
      k.ids += q.ids_per_true_line / kSeeds;
    }
  }
  std::string table;
  for (const Config& k : c) {
    table += std::string(k.name) + ": coverage " + std::to_string(k.coverage) + ", spurious " +
             std::to_string(k.spurious) + ", IDs per segment " + std::to_string(k.ids) + "\n";
  }
  const Config &robust = c[0], &no_hibernation = c[1], &no_handover = c[2], &no_bridge = c[3];
  EXPECT_LE(robust.ids, 1.4) << table;
  EXPECT_LE(robust.spurious, 0.03) << table;
  // Measured with the merges by evidence: coverage 0.774, 0.709, 0.774,
  // 0.773; IDs per segment 1.275, 1.400, 1.347, 1.263.
  EXPECT_GT(robust.coverage, no_hibernation.coverage + 0.03) << table;
  EXPECT_LT(robust.ids, no_hibernation.ids) << table;
  EXPECT_LT(robust.ids, no_handover.ids - 0.03) << table;
  EXPECT_GE(robust.coverage, no_handover.coverage - 0.01) << table;
  // Bridged crossings gained 0.04 IDs per segment here before the merges by
  // evidence kept more lines apart; since, their gain on dense-64 is within
  // the seeds' noise (seeds 1-10: 1.317 -> 1.275, 11-20: 1.339 -> 1.350), so
  // this only checks that they cost nothing beyond it. Their own tests
  // (test_crossings.cpp) show what they do at a crossing.
  EXPECT_LT(robust.ids, no_bridge.ids + 0.03) << table;
  EXPECT_GE(robust.coverage, no_bridge.coverage - 0.01) << table;
}

TEST_F(PresetQuality, PowerlineFlightIsUnchangedByTheRobustPreset) {
  const auto [paper, robust] = run_presets("powerline-flight", 7, 8.0);
  EXPECT_TRUE(Bounds::good(robust)) << robust.json({});
  EXPECT_LE(robust.ids_per_true_line, paper.ids_per_true_line);
  EXPECT_GE(robust.coverage, paper.coverage - 0.005);
}

}  // namespace
}  // namespace pltrack::sim
