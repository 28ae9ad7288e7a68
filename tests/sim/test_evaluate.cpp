// The quality evaluation on hand-made tracks and truth with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "io/input_error.hpp"
#include "sim/evaluate.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::sim {
namespace {

constexpr Micros kTick = 20000;
constexpr double kDeg = M_PI / 180;

TruthRow truth(Micros t, int line, double x, double y, double theta = 0, double length = 300, bool visible = true) {
  TruthRow r;
  r.t = t;
  r.line = line;
  r.x = x;
  r.y = y;
  r.theta = theta;
  r.length = length;
  r.visible = visible;
  return r;
}

TrackSample track(Micros t, std::int64_t id, double x, double y, double theta = 0) { return {t, id, x, y, theta}; }

// Two still horizontal lines at y = 50 and y = 150, 50 ticks (0 .. 0.98 s).
std::vector<TruthRow> two_still_lines() {
  std::vector<TruthRow> t;
  for (int k = 0; k < 50; ++k) {
    t.push_back(truth(k * kTick, 0, 170, 50));
    t.push_back(truth(k * kTick, 1, 170, 150));
  }
  return t;
}

TEST(Evaluate, PerfectTracksScorePerfectly) {
  std::vector<TrackSample> tr;
  for (int k = 0; k < 50; ++k) {
    tr.push_back(track(k * kTick, 0, 150, 50));  // 20 px along the line from its midpoint: fine
    tr.push_back(track(k * kTick, 1, 190, 150));
  }
  const Quality q = evaluate(tr, two_still_lines(), {});
  EXPECT_EQ(q.eval_ticks, 50u);
  EXPECT_EQ(q.visible_pairs, 100u);
  EXPECT_DOUBLE_EQ(q.coverage, 1.0);
  EXPECT_DOUBLE_EQ(q.spurious_fraction, 0.0);
  EXPECT_DOUBLE_EQ(q.ids_per_true_line, 1.0);
  EXPECT_EQ(q.id_switches, 0u);
  EXPECT_NEAR(q.position_rmse_px, 0.0, 1e-12);
  EXPECT_NEAR(q.angle_rmse_deg, 0.0, 1e-12);
  EXPECT_NEAR(q.mean_lifetime_s, 0.98, 1e-12);
  EXPECT_EQ(q.lines_with_one_id, 2u);
}

TEST(Evaluate, CountsIdSwitchesAndLifetimes) {
  std::vector<TruthRow> t;
  std::vector<TrackSample> tr;
  for (int k = 0; k < 50; ++k) {
    t.push_back(truth(k * kTick, 0, 170, 50));
    tr.push_back(track(k * kTick, k < 25 ? 5 : 7, 170, 50));
  }
  const Quality q = evaluate(tr, t, {});
  EXPECT_EQ(q.id_switches, 1u);
  EXPECT_DOUBLE_EQ(q.ids_per_true_line, 2.0);
  EXPECT_DOUBLE_EQ(q.coverage, 1.0);
  EXPECT_EQ(q.ids, 2u);
  EXPECT_NEAR(q.mean_lifetime_s, 0.48, 1e-12);
  EXPECT_NEAR(q.lines[0].main_id_fraction, 0.5, 1e-12);

  // Back and forth: A, B, A is two switches.
  for (int k = 40; k < 50; ++k) tr[static_cast<std::size_t>(k)].id = 5;
  EXPECT_EQ(evaluate(tr, t, {}).id_switches, 2u);
}

TEST(Evaluate, MatchesOneToOneAndCountsDuplicatesAsSpurious) {
  std::vector<TrackSample> tr;
  for (int k = 0; k < 50; ++k) {
    tr.push_back(track(k * kTick, 0, 170, 51.0));  // 1 px off
    tr.push_back(track(k * kTick, 1, 170, 49.5));  // 0.5 px off: the better match
  }
  const Quality q = evaluate(tr, two_still_lines(), {});
  EXPECT_EQ(q.matched_rows, 50u);
  EXPECT_DOUBLE_EQ(q.spurious_fraction, 0.5);
  EXPECT_DOUBLE_EQ(q.duplicate_fraction, 0.5);
  EXPECT_DOUBLE_EQ(q.coverage, 0.5);  // line 1 has no track
  EXPECT_NEAR(q.position_rmse_px, 0.5, 1e-9);
  EXPECT_EQ(q.lines[0].ids, 1u);
}

TEST(Evaluate, AnEstablishedTrackKeepsItsLineAgainstACloserDuplicate) {
  std::vector<TrackSample> tr;
  for (int k = 0; k < 50; ++k) {
    tr.push_back(track(k * kTick, 1, 170, 51.0));
    if (k >= 10 && k <= 20) tr.push_back(track(k * kTick, 2, 170, 50.2));
  }
  const Quality q = evaluate(tr, two_still_lines(), {});
  EXPECT_EQ(q.id_switches, 0u);
  EXPECT_EQ(q.lines[0].ids, 1u);
  EXPECT_EQ(q.duplicate_rows, 11u);
}

TEST(Evaluate, CoverageCountsTicksWithoutAnyTrackRow) {
  std::vector<TrackSample> tr;
  for (int k = 0; k < 25; ++k) {
    tr.push_back(track(k * kTick, 0, 170, 50));
    tr.push_back(track(k * kTick, 1, 170, 150));
  }
  const Quality q = evaluate(tr, two_still_lines(), {});
  EXPECT_EQ(q.eval_ticks, 50u);
  EXPECT_DOUBLE_EQ(q.coverage, 0.5);
  EXPECT_DOUBLE_EQ(q.spurious_fraction, 0.0);
}

TEST(Evaluate, TracksAwayFromEveryLineAreSpurious) {
  std::vector<TrackSample> tr;
  for (int k = 0; k < 50; ++k) tr.push_back(track(k * kTick, 0, 170, 100));
  const Quality q = evaluate(tr, two_still_lines(), {});
  EXPECT_DOUBLE_EQ(q.spurious_fraction, 1.0);
  EXPECT_DOUBLE_EQ(q.coverage, 0.0);
  EXPECT_DOUBLE_EQ(q.ids_per_true_line, 0.0);
  EXPECT_EQ(q.true_ids, 0u);
}

TEST(Evaluate, GatesOnAngleDistanceAndExtent) {
  auto matched = [](double x, double y, double theta) {
    const std::vector<TrackSample> tr = {track(0, 0, x, y, theta)};
    return evaluate(tr, {truth(0, 0, 170, 50, 0, 100)}, {}).matched_rows == 1;
  };
  EXPECT_TRUE(matched(170, 50, 2.9 * kDeg));
  EXPECT_FALSE(matched(170, 50, 3.1 * kDeg));
  EXPECT_TRUE(matched(170, 50, M_PI - 2.9 * kDeg));  // undirected
  EXPECT_TRUE(matched(170, 52.9, 0));
  EXPECT_FALSE(matched(170, 53.1, 0));
  EXPECT_TRUE(matched(170 + 59, 50, 0));   // within half the length + 10 px
  EXPECT_FALSE(matched(170 + 61, 50, 0));  // beyond the visible segment
}

TEST(Evaluate, InvisibleTruthIsNotCounted) {
  std::vector<TruthRow> t;
  std::vector<TrackSample> tr;
  for (int k = 0; k < 10; ++k) {
    t.push_back(truth(k * kTick, 0, 170, 50, 0, 10, false));
    tr.push_back(track(k * kTick, 0, 170, 50));
  }
  const Quality q = evaluate(tr, t, {});
  EXPECT_EQ(q.visible_pairs, 0u);
  EXPECT_EQ(q.true_lines, 0u);
  EXPECT_DOUBLE_EQ(q.spurious_fraction, 1.0);
}

TEST(Evaluate, InterpolatesTruthBetweenSamplesAndFollowsTheTrackGrid) {
  // Truth every 1 ms but offset by 0.5 ms; a line moving down at 1000 px/s;
  // tracks on a 20 ms grid anchored at 5 ms, exactly on the line.
  std::vector<TruthRow> t;
  for (Micros us = 500; us <= 400500; us += 1000) t.push_back(truth(us, 0, 170, 50 + 1e-3 * static_cast<double>(us)));
  std::vector<TrackSample> tr;
  for (Micros us = 5000; us <= 400000; us += kTick) tr.push_back(track(us, 3, 160, 50 + 1e-3 * static_cast<double>(us)));
  const Quality q = evaluate(tr, t, {});
  EXPECT_EQ(q.eval_ticks, 20u);  // 5 ms, 25 ms, ..., 385 ms
  EXPECT_DOUBLE_EQ(q.coverage, 1.0);
  EXPECT_LT(q.position_rmse_px, 1e-6);
  EXPECT_EQ(q.off_grid_rows, 0u);
  EXPECT_EQ(q.moving_pairs, 20u);
}

TEST(Evaluate, SplitsCoverageIntoMovingAndStill) {
  std::vector<TruthRow> t;
  std::vector<TrackSample> tr;
  for (int k = 0; k < 100; ++k) {
    const double y = k < 50 ? 50 + 0.4 * k : 70;  // 20 px/s, then still
    t.push_back(truth(k * kTick, 0, 170, y));
    if (k <= 50) tr.push_back(track(k * kTick, 0, 170, y));
  }
  // Speeds come from the neighbouring samples: tick 50 still moves at 10 px/s.
  const Quality q = evaluate(tr, t, {});
  EXPECT_EQ(q.moving_pairs, 51u);
  EXPECT_EQ(q.still_pairs, 49u);
  EXPECT_NEAR(q.coverage_moving, 1.0, 1e-12);
  EXPECT_NEAR(q.coverage_still, 0.0, 1e-12);
  EXPECT_NEAR(q.coverage, 0.51, 1e-12);
}

TEST(Evaluate, IgnoresInitializingRows) {
  const std::vector<TrackSample> tr = {track(0, -1, 170, 50), track(0, 4, 170, 150)};
  const Quality q = evaluate(tr, {truth(0, 0, 170, 50), truth(0, 1, 170, 150)}, {});
  EXPECT_EQ(q.track_rows, 1u);
  EXPECT_DOUBLE_EQ(q.coverage, 0.5);
}

TEST(EvaluateCsv, BadInputNamesFileAndLine) {
  pltrack::test::TempDir tmp;
  const std::string p = tmp.file("t.csv");
  pltrack::test::write_file(p, "t_us,id,state,x,y,theta_rad\n0,1,ACTIVE,1,2,0\n20000,1,ACTIVE,abc,2,0\n");
  try {
    read_tracks_csv(p);
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(p + ":3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("x"), std::string::npos) << e.what();
  }
  pltrack::test::write_file(p, "t_us,line,x,y\n0,1,2,3\n");
  EXPECT_THROW(read_truth_csv(p), io::InputError);  // no theta_rad column
  pltrack::test::write_file(p, "t_us,line,x,y,theta_rad,length_px,visible\n0,1,2,3,0,100,2\n");
  EXPECT_THROW(read_truth_csv(p), io::InputError);  // visible must be 0/1
  EXPECT_THROW(read_truth_csv(tmp.file("missing.csv")), io::InputError);
}

}  // namespace
}  // namespace pltrack::sim
