// The match index (reference/match_index.hpp) against match_event, the
// definition of the match step: on every filtered event of real and
// simulated streams both must give the same verdict, including the order
// of the matching clusters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "io/reader.hpp"
#include "reference/match_index.hpp"
#include "reference/reference_backend.hpp"
#include "sim/sim_run.hpp"
#include "tests/support/test_data.hpp"
#include "tests/tracker/support.hpp"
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

namespace pltrack {
namespace {

using Access = TrackerCoreTestAccess;

bool same_verdict(const MatchVerdict& a, const MatchVerdict& b) {
  if (a.line_matches != b.line_matches || (a.line_matches == 1 && a.line != b.line)) return false;
  if (a.line_matches >= 1) return true;
  return std::vector<int>(a.clusters, a.clusters + a.n_clusters) == std::vector<int>(b.clusters, b.clusters + b.n_clusters);
}

// Random states (moving, still and hibernated lines of every length and
// angle, clusters, objects appended mid-interval) and events near them.
TEST(MatchIndex, SameVerdictsOnRandomStates) {
  const SensorSize sensor{346, 260};
  std::uint64_t matched_lines = 0, matched_clusters = 0, queries = 0, mismatches = 0;
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    TrackerCore core(sensor, Params{}, nullptr);
    core.advance_to(0);  // anchored, next tick at 5 ms
    MatchIndex index(sensor);
    std::vector<std::pair<double, double>> anchors;  // points near which events fall
    auto add_objects = [&](int lines, int clusters) {
      for (int i = 0; i < lines; ++i) {
        const double x0 = uni(-40, 386), y0 = uni(-40, 300), a = uni(0, 3.1416), len = uni(5, 300);
        const double x1 = x0 + len * std::cos(a), y1 = y0 + len * std::sin(a);
        const auto state = static_cast<LineState>(rng() % 3);
        auto pts = (rng() % 2) ? test::segment(x0, y0, x1, y1, -20000, static_cast<Micros>(rng() % 400))
                               : test::still_segment(x0, y0, x1, y1, -20000);
        if (pts.size() < 3) continue;
        Access::add_line(core, pts, state, -20000);
        anchors.push_back({(x0 + x1) / 2, (y0 + y1) / 2});
        anchors.push_back({x0, y0});
      }
      for (int i = 0; i < clusters; ++i) {
        const double x0 = uni(0, 346), y0 = uni(0, 260), a = uni(0, 3.1416), len = uni(3, 40);
        Access::add_cluster(core, test::segment(x0, y0, x0 + len * std::cos(a), y0 + len * std::sin(a), -1000, 10));
        anchors.push_back({x0, y0});
      }
    };
    add_objects(static_cast<int>(rng() % 60), static_cast<int>(rng() % 60));
    std::vector<int> want_c, got_c;
    for (int round = 0; round < 2; ++round) {
      for (int k = 0; k < 3000; ++k) {
        double x = uni(0, 346), y = uni(0, 260);
        if (k % 3 != 0 && !anchors.empty()) {
          const auto& p = anchors[rng() % anchors.size()];
          x = p.first + uni(-25, 25);
          y = p.second + uni(-25, 25);
        }
        if (!sensor.contains(static_cast<int>(x), static_cast<int>(y)) || x < 0 || y < 0) continue;
        const Event e{static_cast<Micros>(rng() % 5000), static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 1};
        const MatchVerdict want = match_event(core, e, want_c);
        const MatchVerdict got = index.match(core, e, got_c);
        ++queries;
        mismatches += !same_verdict(want, got);
        matched_lines += want.line_matches > 0;
        matched_clusters += want.line_matches == 0 && want.n_clusters > 0;
      }
      add_objects(5, 5);  // as promotions and chains would, between two ticks
    }
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_GT(matched_lines, queries / 50) << "events must hit lines, or this tests little";
  EXPECT_GT(matched_clusters, queries / 200);
}

struct Labels final : public TrackerObserver {
  void on_label(std::uint64_t index, Label label, std::int64_t object) override {
    text += std::to_string(index) + ',' + label_name(label) + ',' + std::to_string(object) + '\n';
  }
  std::string text;
};

void expect_same_counts(const CoreCounts& a, const CoreCounts& b, const std::string& what) {
  EXPECT_EQ(a.events, b.events) << what;
  for (int l = 0; l < 5; ++l) EXPECT_EQ(a.by_label[l], b.by_label[l]) << what << " label " << l;
  EXPECT_EQ(a.clusters_created, b.clusters_created) << what;
  EXPECT_EQ(a.lines_created, b.lines_created) << what;
  EXPECT_EQ(a.promotions_merged, b.promotions_merged) << what;
  EXPECT_EQ(a.ids_given, b.ids_given) << what;
  EXPECT_EQ(a.ticks, b.ticks) << what;
}

// MatchIndex::commit does not branch on the filter verdict: it lists the
// passed events and commits the rejected ones between them as runs, or,
// when nobody records labels, all of them at once. Labels (their indices
// and order) and every count must be those of the event-by-event loop, with
// and without a label observer, for microbatches of 1 event to whole streams.
TEST(MatchIndex, CommitOfRejectedRunsEqualsTheEventByEventLoop) {
  test::TempDir tmp;
  sim::SimRunOptions so;
  so.scenario = "dense-64";
  so.seed = 2;
  so.duration_s = 0.4;
  so.events_path = tmp.file("events.bin");
  sim::simulate_files(so);
  SensorSize sensor;
  const EventBatch events = read_all(so.events_path, sensor);
  const Params p;
  for (const std::size_t batch : {std::size_t{1}, std::size_t{7}, std::size_t{4096}, std::size_t{1} << 20}) {
    const std::string what = "batch " + std::to_string(batch);
    Labels want_labels, got_labels;
    // ComparingBackend commits event by event (commit_rejected per rejected event).
    Tracker want(sensor, p, std::make_unique<ComparingBackend>(sensor, p), &want_labels, batch);
    Tracker got(sensor, p, std::make_unique<ReferenceBackend>(sensor, p), &got_labels, batch);
    Tracker quiet(sensor, p, std::make_unique<ReferenceBackend>(sensor, p), nullptr, batch);
    for (Tracker* t : {&want, &got, &quiet}) {
      t->push(events);
      t->finish();
    }
    EXPECT_GT(want.core().counts().by_label[static_cast<int>(Label::Filtered)], 1000u);
    // (Not EXPECT_EQ on the texts: gtest's diff of two megabyte strings runs out of memory.)
    const auto [w, g] = std::mismatch(want_labels.text.begin(), want_labels.text.end(), got_labels.text.begin(),
                                      got_labels.text.end());
    EXPECT_TRUE(w == want_labels.text.end() && g == got_labels.text.end())
        << what << ": labels differ from byte " << (w - want_labels.text.begin()) << ": want \""
        << std::string(w, std::min(w + 40, want_labels.text.end())) << "\", got \""
        << std::string(g, std::min(g + 40, got_labels.text.end())) << "\"";
    expect_same_counts(got.core().counts(), want.core().counts(), what + " (labels)");
    expect_same_counts(quiet.core().counts(), want.core().counts(), what + " (no labels)");
  }
}

}  // namespace
}  // namespace pltrack
