// The per-line parts of the ticks through a ParallelLoop (what the tbb
// backend runs on several threads): the same labels and track rows as the
// core's own loop, whatever the order of the iterations and whichever slot
// each gets, on streams with many lines, merges, deletions, ID hand-overs
// and hibernation.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "reference/reference_backend.hpp"
#include "tests/support/event_files.hpp"
#include "tests/support/synth.hpp"
#include "tests/support/test_data.hpp"
#include "tests/support/tracker_run.hpp"
#include "tracker/parallel_loop.hpp"
#include "tracker/tracker.hpp"

namespace pltrack {
namespace {

// One thread, but another order than the core's: ranges of 1 to 3
// iterations, the last range first, slots rotating. Every loop goes
// through run() (min_work 0).
class ScrambledLoop final : public ParallelLoop {
 public:
  int slots() const override { return 3; }
  std::uint64_t min_work() const override { return 0; }
  void run(std::size_t n, const Body& body) override {
    std::vector<std::pair<std::size_t, std::size_t>> ranges;
    for (std::size_t b = 0; b < n;) {
      const std::size_t w = 1 + (b + runs) % 3;
      ranges.emplace_back(b, std::min(n, b + w));
      b += w;
    }
    int slot = static_cast<int>(runs % 3);
    for (auto it = ranges.rbegin(); it != ranges.rend(); ++it) {
      body(slot, it->first, it->second);
      slot = (slot + 1) % 3;
    }
    ++runs;
    iterations += n;
  }
  std::uint64_t runs = 0, iterations = 0;
};

// The reference backend, offering the scrambled loop to the core.
class LoopedReference final : public Backend {
 public:
  LoopedReference(SensorSize sensor, const Params& params, ParallelLoop& loop) : inner_(sensor, params), loop_(loop) {}
  std::string name() const override { return "reference"; }
  void prepare(const EventBatch& events) override { inner_.prepare(events); }
  void process(const EventBatch& events, std::size_t begin, std::size_t end, TrackerCore& core) override {
    inner_.process(events, begin, end, core);
  }
  ParallelLoop* parallel_loop() override { return &loop_; }

 private:
  ReferenceBackend inner_;
  ParallelLoop& loop_;
};

// Returns how many loops went through the scrambled loop.
std::uint64_t expect_same_through_loop(const EventBatch& s, SensorSize sensor, const Params& p, const std::string& what,
                                       std::size_t* rows = nullptr) {
  ScrambledLoop loop;
  const auto plain = test::run_stream(s, sensor, p, std::make_unique<ReferenceBackend>(sensor, p), 4096);
  const auto looped = test::run_stream(s, sensor, p, std::make_unique<LoopedReference>(sensor, p, loop), 4096);
  EXPECT_TRUE(plain.first == looped.first) << what << ": labels differ";
  EXPECT_TRUE(plain.second == looped.second) << what << ": track rows differ";
  if (rows) *rows += static_cast<std::size_t>(std::count(plain.second.begin(), plain.second.end(), '\n'));
  return loop.runs;
}

TEST(ParallelLoop, ChecksInAnyOrderGiveTheSameOutputsOnSyntheticStreams) {
  std::size_t rows = 0;
  std::uint64_t loops = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const test::SynthOptions so = test::synth_options(4 + static_cast<int>(seed % 9), 300000);
    const EventBatch s = test::synth_stream(seed, so);
    Params p;
    if (seed % 3 == 0) p.hibernation = false;
    if (seed % 4 == 1) p = preset_params("robust");  // ID hand-over, birth joins
    if (seed % 5 == 2) p.output_initializing = true, p.flush_final_check = true;
    if (seed % 6 == 4) p.refit_interval_us = 2500, p.check_interval_us = 10000;
    loops += expect_same_through_loop(s, so.sensor, p, "seed " + std::to_string(seed), &rows);
  }
  EXPECT_GT(rows, 50u) << "the streams must produce tracks, or the test proves little";
  EXPECT_GT(loops, 500u) << "ticks with two lines or more must go through the loop";
}

TEST(ParallelLoop, ChecksInAnyOrderGiveTheSameOutputsOnManyLines) {
  // dense-64: dozens of lines at every check, with trimming, merges and deletions.
  for (const char* preset : {"paper", "robust"}) {
    test::TempDir tmp;
    const test::LoadedEvents dense = test::simulate_events(tmp, "dense.bin", "dense-64", 0.4);
    std::size_t rows = 0;
    const std::uint64_t loops = expect_same_through_loop(dense.events, dense.sensor, preset_params(preset),
                                                         std::string("dense-64, ") + preset, &rows);
    EXPECT_GT(rows, 200u);
    EXPECT_GT(loops, 100u);
  }
}

}  // namespace
}  // namespace pltrack
