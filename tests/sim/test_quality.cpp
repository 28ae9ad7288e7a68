// Quality regression: a short power-line flight, tracked by the real
// tracker, must be covered with one ID per line; the bounds are tight
// enough that the tracker without hibernation, or a wrong ground truth,
// fails them.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/track_run.hpp"
#include "sim/evaluate.hpp"
#include "sim/sim_run.hpp"
#include "sim/vec2.hpp"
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

}  // namespace
}  // namespace pltrack::sim
