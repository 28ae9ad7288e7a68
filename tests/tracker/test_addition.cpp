// Spec §4 (line addition), §5 (cluster addition and merging), §9 (promotion).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core_fixture.hpp"

namespace pltrack {
namespace {

using test::CoreTest;
using test::still_segment;

using LineAddition = CoreTest;

TEST_F(LineAddition, NoMatchingLineLeavesTheEventUnassigned) {
  add_line(still_segment(100, 100, 160, 100, 0), LineState::Active);
  EXPECT_EQ(probe(130, 110, 1000), Label::Unassigned);
  EXPECT_EQ(lines()[0].events.size(), 61u);
}

TEST_F(LineAddition, OneMatchingLineTakesTheEvent) {
  add_line(still_segment(100, 100, 160, 100, 0), LineState::Active);
  const Line& other = add_line(still_segment(100, 120, 160, 120, 0), LineState::Active);
  EXPECT_EQ(probe(130, 101, 1000), Label::Line);
  EXPECT_EQ(rec.last_object(), lines()[0].key);
  EXPECT_EQ(lines()[0].events.size(), 62u);
  EXPECT_EQ(lines()[0].last_event_t, 1000);
  EXPECT_EQ(other.events.size(), 61u);
}

TEST_F(LineAddition, TwoMatchingLinesDropTheEvent) {
  add_line(still_segment(100, 100, 160, 100, 0), LineState::Active);
  add_line(still_segment(100, 102, 160, 102, 0), LineState::Active);
  EXPECT_EQ(probe(130, 101, 1000), Label::Dropped);
  EXPECT_EQ(lines()[0].events.size(), 61u);
  EXPECT_EQ(lines()[1].events.size(), 61u);
  EXPECT_EQ(unassigned().at(1, 130, 101), kNever) << "a dropped event is not stored as unassigned";
}

TEST_F(LineAddition, DistanceToTheLineMustBeBelowTheThreshold) {
  add_line(still_segment(100, 100, 160, 100, 0), LineState::Active);
  EXPECT_EQ(probe(130, 101, 1000), Label::Line);  // 1 px < 1.8 px
  EXPECT_NE(probe(140, 102, 1000), Label::Line);  // 2 px
  params.line_add_distance_px = 2.5;
  reset();
  add_line(still_segment(100, 100, 160, 100, 0), LineState::Active);
  EXPECT_EQ(probe(140, 102, 1000), Label::Line);
}

TEST_F(LineAddition, ReachIsHalfTheLengthPlusTenPixels) {
  const Line& l = add_line(still_segment(100, 100, 160, 100, 0), LineState::Active);
  // 61 pixels: sqrt(12 * sample variance) = sqrt(61 * 62)
  ASSERT_NEAR(l.fit.length, std::sqrt(61.0 * 62.0), 1e-9);
  ASSERT_NEAR(l.fit.gx, 130.0, 1e-9);
  // reach = 30.75 + 10 = 40.75 px from the midpoint
  EXPECT_EQ(probe(170, 100, 1000), Label::Line);
  EXPECT_NE(probe(171, 100, 1000), Label::Line);
  EXPECT_EQ(probe(90, 100, 1000), Label::Line);
  EXPECT_NE(probe(89, 100, 1000), Label::Line);
}

TEST_F(LineAddition, ALineGrowsAlongAContinuousEdgeOverRefits) {
  add_line(still_segment(100, 100, 160, 100, 0), LineState::Active);
  // The edge continues to x = 200, one new pixel every 0.5 ms: each refit
  // lets the line reach 10 px further.
  for (int k = 0; k < 40; ++k) {
    EXPECT_EQ(probe(161 + k, 100, 20500 + 500 * k), Label::Line) << "x = " << 161 + k;
  }
}

TEST_F(LineAddition, ALineDoesNotBridgeAFifteenPixelGap) {
  add_line(still_segment(100, 100, 160, 100, 0), LineState::Active);
  // A collinear edge that starts 15 px after the line's end.
  for (int k = 0; k < 26; ++k) {
    EXPECT_NE(probe(175 + k, 100, 20500 + 500 * k), Label::Line) << "x = " << 175 + k;
  }
}

TEST_F(LineAddition, AMovingLineIsTestedAtItsPositionAtTheEventTime) {
  // A vertical line moving +x at 1 px/ms: events at x = 100 + t_ms.
  std::vector<PointEvent> pts;
  for (int i = 0; i <= 20; ++i) {
    for (int y = 100; y <= 160; y += 3) pts.push_back({i * 1000, static_cast<std::int16_t>(100 + i), static_cast<std::int16_t>(y)});
  }
  const Line& l = add_line(pts, LineState::Active);
  ASSERT_NEAR(l.fit.vx, 1.0, 1e-6);
  EXPECT_EQ(probe(124, 130, 24000), Label::Line) << "at 24 ms the line is at x = 124";
  EXPECT_NE(probe(121, 130, 24500), Label::Line) << "3.5 px behind it";
}

TEST_F(LineAddition, AHibernatedLineStandsStillAtItsCentroid) {
  std::vector<PointEvent> pts;
  for (int i = 0; i <= 20; ++i) {
    for (int y = 100; y <= 160; y += 3) pts.push_back({i * 1000, static_cast<std::int16_t>(100 + i), static_cast<std::int16_t>(y)});
  }
  add_line(pts, LineState::Hibernated);
  // Before any tick (so that it cannot wake up): an active line would be at x = 104 now.
  EXPECT_EQ(probe(110, 130, 4000), Label::Line) << "the centroid is at x = 110 whatever the time";
}

class ClusterAddition : public CoreTest {
 protected:
  void SetUp() override {
    params.promotion_min_events = 100000;  // keep the clusters clusters
    reset();
  }
  // Two clusters crossing at (150, 150) at the given angle; returns the fitted angle.
  double two_crossing_clusters(double angle_deg) {
    const double a = angle_deg * std::numbers::pi / 180;
    add_cluster(still_segment(110, 150, 190, 150, 0));
    add_cluster(still_segment(150 - 40 * std::cos(a), 150 - 40 * std::sin(a), 150 + 40 * std::cos(a),
                              150 + 40 * std::sin(a), 0));
    const auto& c = clusters();
    const double dot = std::abs(c[0].fit.dx * c[1].fit.dx + c[0].fit.dy * c[1].fit.dy);
    return std::acos(std::min(1.0, dot)) * 180 / std::numbers::pi;
  }
};

TEST_F(ClusterAddition, ClustersMatchedByOneEventMergeBelowFifteenDegrees) {
  const double fitted = two_crossing_clusters(14);
  ASSERT_GT(fitted, 13.0);
  ASSERT_LT(fitted, 15.0);
  const std::size_t both = clusters()[0].events.size() + clusters()[1].events.size();
  EXPECT_EQ(probe(150, 150, 1000), Label::Cluster);
  EXPECT_EQ(rec.last_object(), clusters()[0].key) << "the first-created cluster survives";
  EXPECT_EQ(live_clusters(), 1u);
  EXPECT_EQ(clusters()[0].events.size(), both + 1);
}

TEST_F(ClusterAddition, ClustersAtSixteenDegreesDoNotMerge) {
  const double fitted = two_crossing_clusters(16);
  ASSERT_GT(fitted, 15.0);
  ASSERT_LT(fitted, 17.0);
  const std::size_t second = clusters()[1].events.size();
  EXPECT_EQ(probe(150, 150, 1000), Label::Cluster);
  EXPECT_EQ(rec.last_object(), clusters()[0].key) << "the event joins the first-created cluster";
  EXPECT_EQ(live_clusters(), 2u);
  EXPECT_EQ(clusters()[1].events.size(), second);
}

TEST_F(ClusterAddition, DistanceLimitsOfTheClusterLine) {
  add_cluster(still_segment(110, 150, 150, 150, 0));  // 41 px, centroid (130, 150)
  EXPECT_EQ(probe(130, 151, 1000), Label::Cluster) << "1 px from the line";
  EXPECT_NE(probe(125, 152, 1000), Label::Cluster) << "2 px from the line";
  EXPECT_EQ(probe(170, 150, 1000), Label::Cluster) << "40 px from the centroid, below one length";
  EXPECT_NE(probe(172, 150, 1000), Label::Cluster) << "42 px: beyond one length";
}

using Promotion = CoreTest;

// A still horizontal cluster of n_px pixels, two events per pixel, with a
// fraction of them 2 px off the line (that sets the smallest eigenvalue).
std::vector<PointEvent> thick_segment(int x0, int n_px, double off_fraction) {
  std::vector<PointEvent> pts;
  int off = 0;
  for (int i = 0; i < 2 * n_px; ++i) {
    const bool far = (i + 1) * off_fraction >= off + 1;
    off += far;
    const int dy = far ? ((off % 2) ? 2 : -2) : 0;
    pts.push_back({static_cast<Micros>((i * 7919) % 41) * 500, static_cast<std::int16_t>(x0 + i / 2),
                   static_cast<std::int16_t>(150 + dy)});
  }
  return pts;
}

TEST_F(Promotion, PlanarClusterBecomesAnInitializingLine) {
  Cluster& c = add_cluster(thick_segment(100, 40, 0.25));
  const double lambda = fit_plane(c.events.moments(), params.degenerate_normal_xy).lambda_min;
  ASSERT_LT(lambda, 1.2);
  ASSERT_GT(lambda, 0.9);
  EXPECT_EQ(probe(120, 150, 21000), Label::Cluster);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].state, LineState::Initializing);
  EXPECT_EQ(lines()[0].promotion_t, 21000);
  EXPECT_EQ(lines()[0].events.size(), 81u);
  EXPECT_EQ(live_clusters(), 0u);
}

TEST_F(Promotion, NonPlanarClusterIsDiscarded) {
  Cluster& c = add_cluster(thick_segment(100, 40, 0.35));
  const double lambda = fit_plane(c.events.moments(), params.degenerate_normal_xy).lambda_min;
  ASSERT_GE(lambda, 1.2);
  ASSERT_LT(lambda, 1.6);
  EXPECT_EQ(probe(120, 150, 21000), Label::Cluster);
  EXPECT_TRUE(lines().empty());
  EXPECT_EQ(live_clusters(), 0u);
  EXPECT_EQ(core->counts().promotions_failed, 1u);
  EXPECT_EQ(unassigned().at(1, 120, 150), kNever) << "discarded events are not written back";
}

TEST_F(Promotion, WaitsForMoreThanThirtyFiveEvents) {
  std::vector<PointEvent> pts = still_segment(100, 150, 133, 150, 0);  // 34 events, 34 px
  add_cluster(pts);
  EXPECT_EQ(probe(120, 150, 21000), Label::Cluster);  // 35: not more than 35
  EXPECT_TRUE(lines().empty());
  EXPECT_EQ(probe(121, 150, 21100), Label::Cluster);  // 36
  EXPECT_EQ(lines().size(), 1u);
}

TEST_F(Promotion, WaitsUntilTheClusterIsThirtyPixelsLong) {
  // 25 px long, 50 events: enough events, too short.
  std::vector<PointEvent> pts = still_segment(100, 150, 124, 150, 0);
  const auto again = still_segment(100, 150, 124, 150, 10000);
  pts.insert(pts.end(), again.begin(), again.end());
  const Cluster& c = add_cluster(pts);
  ASSERT_NEAR(c.fit.length, 25.0, 0.5);
  EXPECT_EQ(probe(110, 150, 21000), Label::Cluster);
  EXPECT_TRUE(lines().empty()) << "promotion waits";
  EXPECT_EQ(live_clusters(), 1u) << "the cluster is kept, not deleted";
  // It grows along the edge; after the next refit it is long enough.
  for (int x = 125; x <= 134; ++x) probe(x, 150, 21500);
  EXPECT_TRUE(lines().empty()) << "the length is the one of the last fit";
  probe(112, 150, 25000);  // after the refit tick at 25 ms
  EXPECT_EQ(lines().size(), 1u);
}

TEST_F(Promotion, AClusterOnAnExistingLineGivesItsEventsToThatLine) {
  add_line(still_segment(100, 100, 180, 100, 0), LineState::Active, 0, 0);
  add_cluster(still_segment(150, 101, 189, 101, 0));  // collinear, overlapping, 1 px off: not matched by the line
  EXPECT_EQ(probe(170, 101, 21000), Label::Line) << "the line takes this event itself";
  // Feed the cluster (beyond the line's reach) until it is promoted.
  EXPECT_EQ(lines().size(), 1u);
  const std::size_t before = lines()[0].events.size();
  std::size_t n_cluster = clusters()[0].events.size();
  for (int x = 191; clusters().size() && clusters()[0].alive && x < 200; ++x) {
    EXPECT_EQ(probe(x, 101, 21000 + x), Label::Cluster);
    ++n_cluster;
  }
  ASSERT_EQ(lines().size(), 1u) << "no new line: the promotion merged into the existing one";
  EXPECT_EQ(core->counts().promotions_merged, 1u);
  EXPECT_EQ(lines()[0].events.size(), before + n_cluster);
}

}  // namespace
}  // namespace pltrack
