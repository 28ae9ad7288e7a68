// MatchGrid against the reference match step (match_event) on real tracker
// states: at the start of every microbatch, for its events and for a lattice
// of probe pixels at both ends of the tick interval, the grid's verdict is
// match_event's.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>

#include "reference/reference_backend.hpp"
#include "tbb/match_grid.hpp"
#include "tests/support/synth.hpp"
#include "tracker/sae_filter.hpp"
#include "tracker/tracker.hpp"

namespace pltrack {
namespace {

struct ProbeCounts {
  std::uint64_t probes = 0, mismatches = 0, with_line = 0, with_clusters = 0, overflows = 0;
};

// The reference backend, plus the comparison before each microbatch commits.
class ProbingBackend final : public Backend {
 public:
  ProbingBackend(SensorSize sensor, const Params& params, int cell_px, ProbeCounts& counts)
      : sensor_(sensor), filter_(sensor, params), grid_(sensor, params, cell_px), counts_(counts) {}
  std::string name() const override { return "probing"; }
  void process(const EventBatch& ev, std::size_t begin, std::size_t end, TrackerCore& core) override {
    const Micros t0 = ev.t[begin], t1 = core.next_tick() - 1;
    grid_.build(core, t0, t1);
    for (std::size_t i = begin; i < end; ++i) probe(core, ev[i]);
    for (int y = 0; y < sensor_.height; y += 3) {
      for (int x = (y / 3) % 3; x < sensor_.width; x += 3) {
        for (const Micros t : {t0, t1}) {
          probe(core, Event{t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 0});
        }
      }
    }
    for (std::size_t i = begin; i < end; ++i) {
      const Event e = ev[i];
      if (filter_.process(e)) {
        core.commit_filtered(e, match_event(core, e, scratch_));
      } else {
        core.commit_rejected(e);
      }
    }
  }

 private:
  void probe(const TrackerCore& core, const Event& e) {
    ++counts_.probes;
    const MatchVerdict want = match_event(core, e, scratch_);
    const SnapVerdict got = grid_.match(e);
    bool same = got.line_matches == want.line_matches;
    if (same && want.line_matches >= 1) same = got.line == want.line;
    if (same && want.line_matches == 0) {
      // The inline list, or "more" and the full list.
      const std::vector<int> expected(want.clusters, want.clusters + want.n_clusters);
      if (want.n_clusters <= SnapVerdict::kInline) {
        same = std::vector<int>(got.clusters, got.clusters + got.n_clusters) == expected;
      } else {
        grid_.matching_clusters(e, list_);
        same = got.n_clusters == SnapVerdict::kInline + 1 && list_ == expected &&
               std::equal(got.clusters, got.clusters + SnapVerdict::kInline, expected.begin());
        ++counts_.overflows;
      }
    }
    if (!same) ++counts_.mismatches;
    if (want.line_matches >= 1) ++counts_.with_line;
    if (want.n_clusters >= 1) ++counts_.with_clusters;
  }

  SensorSize sensor_;
  SaeFilter filter_;
  MatchGrid grid_;
  ProbeCounts& counts_;
  std::vector<int> scratch_, list_;
};

TEST(MatchGrid, EqualsTheReferenceMatchStepOnTrackerStates) {
  ProbeCounts total;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const test::SynthOptions so = test::synth_options(4 + static_cast<int>(seed % 5), 300000);
    const EventBatch s = test::synth_stream(seed, so);
    Params p;
    if (seed % 2 == 0) p.hibernation = false;
    const int cell_px = std::array{1, 7, 16, 64, 500, 16}[seed - 1];
    ProbeCounts counts;
    Tracker tr(so.sensor, p, std::make_unique<ProbingBackend>(so.sensor, p, cell_px, counts), nullptr, 3000);
    tr.push(s);
    tr.finish();
    EXPECT_EQ(counts.mismatches, 0u) << "seed " << seed << " cell " << cell_px;
    total.probes += counts.probes;
    total.with_line += counts.with_line;
    total.with_clusters += counts.with_clusters;
    total.overflows += counts.overflows;
  }
  // Many probes hit lines and clusters, or the comparison proves little.
  EXPECT_GT(total.with_line, 20000u);
  EXPECT_GT(total.with_clusters, 2000u);
  std::printf("probes %llu, with a line %llu, with clusters %llu, more than %d clusters %llu\n",
              static_cast<unsigned long long>(total.probes), static_cast<unsigned long long>(total.with_line),
              static_cast<unsigned long long>(total.with_clusters), SnapVerdict::kInline,
              static_cast<unsigned long long>(total.overflows));
}

}  // namespace
}  // namespace pltrack
