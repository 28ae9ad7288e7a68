// The match index (reference/match_index.hpp) against match_event, the
// definition of the match step: on every filtered event of real and
// simulated streams both must give the same verdict, including the order
// of the matching clusters.
#include <gtest/gtest.h>

#include <string>

#include "io/reader.hpp"
#include "reference/match_index.hpp"
#include "reference/reference_backend.hpp"
#include "sim/sim_run.hpp"
#include "tests/support/test_data.hpp"
#include "tracker/sae_filter.hpp"
#include "tracker/tracker.hpp"

namespace pltrack {
namespace {

// Computes both verdicts for every filtered event, records disagreements,
// and commits match_event's.
class ComparingBackend final : public Backend {
 public:
  ComparingBackend(SensorSize sensor, const Params& params) : filter_(sensor, params), index_(sensor) {}
  std::string name() const override { return "comparing"; }
  void process(const EventBatch& events, std::size_t begin, std::size_t end, TrackerCore& core) override {
    for (std::size_t i = begin; i < end; ++i) {
      const Event e = events[i];
      if (!filter_.process(e)) {
        core.commit_rejected(e);
        continue;
      }
      const MatchVerdict want = match_event(core, e, want_clusters_);
      const MatchVerdict got = index_.match(core, e, got_clusters_);
      ++compared;
      if (!same(want, got)) {
        if (mismatches++ == 0) first_mismatch = i;
      }
      core.commit_filtered(e, want);
    }
  }

  std::uint64_t compared = 0, mismatches = 0;
  std::size_t first_mismatch = 0;
  const MatchIndex& index() const { return index_; }

 private:
  static bool same(const MatchVerdict& a, const MatchVerdict& b) {
    if (a.line_matches != b.line_matches) return false;
    if (a.line_matches == 1) return a.line == b.line;
    if (a.line_matches >= 2) return true;
    if (a.n_clusters != b.n_clusters) return false;
    for (int k = 0; k < a.n_clusters; ++k) {
      if (a.clusters[k] != b.clusters[k]) return false;
    }
    return true;
  }

  SaeFilter filter_;
  MatchIndex index_;
  std::vector<int> want_clusters_, got_clusters_;
};

EventBatch read_all(const std::string& path, SensorSize& sensor, std::optional<SensorSize> override_sensor = {}) {
  io::ReaderOptions o;
  o.sensor = override_sensor;
  auto reader = io::open_events(path, o);
  EventBatch all, b;
  while (reader->next_batch(b, 1 << 16)) {
    for (std::size_t i = 0; i < b.size(); ++i) all.push_back(b[i]);
  }
  sensor = reader->sensor();
  return all;
}

void expect_same_verdicts(const EventBatch& events, SensorSize sensor, const Params& params, std::size_t max_batch) {
  auto backend = std::make_unique<ComparingBackend>(sensor, params);
  ComparingBackend* cmp = backend.get();
  Tracker t(sensor, params, std::move(backend), nullptr, max_batch);
  for (std::size_t b = 0; b < events.size(); b += 1 << 16) {
    EventBatch part;
    for (std::size_t i = b; i < std::min(events.size(), b + (1 << 16)); ++i) part.push_back(events[i]);
    t.push(part);
  }
  t.finish();
  EXPECT_GT(cmp->compared, 1000u);
  EXPECT_GT(cmp->index().indexed_queries(), cmp->compared / 2) << "the grid must answer most queries, or this tests nothing";
  EXPECT_EQ(cmp->mismatches, 0u) << "first at event " << cmp->first_mismatch;
}

struct SimCase {
  const char* scenario;
  double seconds;
  std::uint64_t seed;
};

class MatchIndexSim : public ::testing::TestWithParam<SimCase> {};

TEST_P(MatchIndexSim, SameVerdictsAsMatchEvent) {
  const SimCase& c = GetParam();
  test::TempDir tmp;
  sim::SimRunOptions so;
  so.scenario = c.scenario;
  so.seed = c.seed;
  so.duration_s = c.seconds;
  so.events_path = tmp.file("events.bin");
  sim::simulate_files(so);
  SensorSize sensor;
  const EventBatch events = read_all(so.events_path, sensor);
  for (const bool hibernation : {true, false}) {
    Params p;
    p.hibernation = hibernation;
    expect_same_verdicts(events, sensor, p, 1 << 20);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, MatchIndexSim,
                         ::testing::Values(SimCase{"powerline-flight", 3, 1}, SimCase{"powerline-flight", 2, 7},
                                           SimCase{"dense-64", 1.5, 1}, SimCase{"texture-clutter", 2, 3},
                                           SimCase{"parallel-pass", 2, 2}),
                         [](const auto& info) {
                           std::string n = std::string(info.param.scenario) + "_" + std::to_string(info.param.seed);
                           for (char& ch : n) {
                             if (ch == '-') ch = '_';
                           }
                           return n;
                         });

TEST(MatchIndex, SameVerdictsOnAprilTag) {
  PLTRACK_REQUIRE_DATA("davis346_apriltag.txt");
  SensorSize sensor;
  const EventBatch events = read_all(test::data_file("davis346_apriltag.txt"), sensor);
  expect_same_verdicts(events, sensor, Params{}, 1 << 20);
  // Small microbatches: the index must follow objects created mid-interval.
  expect_same_verdicts(events, sensor, Params{}, 7);
}

TEST(MatchIndex, SameVerdictsOnShapes) {
  PLTRACK_REQUIRE_DATA("ecd/shapes_rotation.txt");
  SensorSize sensor;
  const EventBatch events = read_all(test::data_file("ecd/shapes_rotation.txt"), sensor, SensorSize{240, 180});
  expect_same_verdicts(events, sensor, Params{}, 1 << 20);
}

}  // namespace
}  // namespace pltrack
