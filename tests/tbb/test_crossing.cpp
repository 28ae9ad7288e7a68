// More matching clusters than a verdict holds inline (SnapVerdict::kInline):
// streams never produced that in the identity tests (an event that matches a
// cluster joins it instead of starting a new one), so a hand-built state
// does: clusters of different directions crossing at one pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "reference/reference_backend.hpp"
#include "tbb/match_grid.hpp"
#include "tbb/tbb_backend.hpp"
#include "tests/tracker/core_fixture.hpp"

namespace pltrack {
namespace {

class TbbCrossing : public test::CoreTest {
 protected:
  // n clusters of 9 events each through (cx, cy), directions 180/n deg
  // apart, and last one more, 5 deg from the first.
  void add_crossing(int n, double cx, double cy) {
    for (int k = 0; k <= n; ++k) {
      const double a = k < n ? std::numbers::pi * k / n : 5 * std::numbers::pi / 180;
      std::vector<PointEvent> pts;
      for (int q = -4; q <= 4; ++q) {
        pts.push_back({1000 + q + 4, static_cast<std::int16_t>(std::lround(cx + 2 * q * std::cos(a))),
                       static_cast<std::int16_t>(std::lround(cy + 2 * q * std::sin(a)))});
      }
      add_cluster(pts);
    }
  }
};

TEST_F(TbbCrossing, GridListsEveryMatchingCluster) {
  add_crossing(10, 100, 100);
  MatchGrid grid(test::kSensor, params);
  grid.build(*core, 2000, core->next_tick() - 1);
  const Event e{2000, 100, 100, 1};
  std::vector<int> want, got;
  const MatchVerdict ref = match_event(*core, e, want);
  ASSERT_GT(ref.n_clusters, SnapVerdict::kInline);
  const SnapVerdict v = grid.match(e);
  EXPECT_EQ(v.line_matches, 0);
  EXPECT_EQ(v.n_clusters, SnapVerdict::kInline + 1);
  EXPECT_FALSE(v.clusters_complete());
  grid.matching_clusters(e, got);
  EXPECT_EQ(got, want);
}

TEST_F(TbbCrossing, BackendCommitsTheReferenceVerdicts) {
  // Every event passes the filter, so each reaches the match step. The
  // first event joins cluster 0 and merges the last cluster (5 deg off, past
  // the inline list) into it; the others, 18 deg apart, stay for every event.
  params.neighbourhood_min_count = 0;
  params.refractory_same_us = 0;
  params.refractory_opposite_us = 0;
  EventBatch batch;
  for (int k = 0; k < 40; ++k) batch.push_back(Event{2000 + k, static_cast<std::uint16_t>(100 + k % 3 - 1), 100, 1});
  auto run = [&](Backend& backend) {
    reset();
    add_crossing(10, 100, 100);
    core->advance_to(batch.t.front());
    backend.prepare(batch);
    backend.process(batch, 0, batch.size(), *core);
    std::vector<std::int64_t> state;  // labels, then each cluster's liveness and size
    for (const auto& l : rec.labels) state.push_back(static_cast<std::int64_t>(l.label) * 1000 + l.object);
    for (const Cluster& c : clusters()) state.push_back(c.alive ? static_cast<std::int64_t>(c.events.size()) : -1);
    return state;
  };
  ReferenceBackend ref(test::kSensor, params);
  TbbOptions to;
  to.guard.enabled = false;  // the parallel path, whatever the machine's load
  to.threads = 2;
  to.chunk = 7;
  to.helper_min_events = 0;  // a short microbatch, helpers all the same
  TbbBackend tbb(test::kSensor, params, to);
  const auto want = run(ref);
  const auto got = run(tbb);
  EXPECT_EQ(got, want);
  ASSERT_EQ(want.size(), batch.size() + 11);
  EXPECT_EQ(want.front(), static_cast<std::int64_t>(Label::Cluster) * 1000);
  EXPECT_EQ(want.back(), -1) << "the last cluster merged into the first";
}

}  // namespace
}  // namespace pltrack
