// Whole-stream identity: the tbb backend gives the same bytes as the
// reference backend (tracks CSV, labels CSV, every summary member of the
// reference's) on every shared recording the readers can open, on simulated
// and synthetic streams over many seeds, for thread counts 1, 2, 3 and 8 and
// microbatch sizes 1, 7, 4096 and 1,000,000.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

#include "io/input_error.hpp"
#include "reference/reference_backend.hpp"
#include "tbb/tbb_backend.hpp"
#include "tests/support/event_files.hpp"
#include "tests/support/synth.hpp"
#include "tests/support/test_data.hpp"
#include "tests/support/tracker_run.hpp"
#include "tests/tbb/scripted_contention.hpp"

namespace pltrack {
namespace {

const std::size_t kBatchSizes[] = {1, 7, 4096, 1000000};
const int kThreads[] = {1, 2, 3, 8};

// A whole run through run_track with `threads` threads (0: the backend's default).
test::TrackedFile run_file(const std::string& input, const std::string& backend, std::size_t batch, int threads,
                           const test::TempDir& tmp) {
  BackendOptions bo;
  bo.threads = threads;
  bo.tbb_guard = false;  // the parallel path, whatever the machine's load
  return test::track_file(input, backend, batch, tmp, {}, bo);
}

TEST(TbbIdentity, EverySharedRecordingEveryBatchSizeAndThreadCount) {
  PLTRACK_REQUIRE_DATA("davis346_apriltag.txt");
  const std::vector<std::string> files = test::readable_shared_files();
  ASSERT_GE(files.size(), 6u) << "the text recordings at least must be readable";
  test::TempDir tmp;
  for (const std::string& f : files) {
    const std::string name = std::filesystem::path(f).filename().string();
    for (const std::size_t batch : kBatchSizes) {
      // Microbatches of one or seven events: a prefix keeps the run short.
      std::string input = f;
      if (batch == 1) input = test::prefix_file(f, 8000, tmp, "prefix");
      if (batch == 7) input = test::prefix_file(f, 40000, tmp, "prefix");
      const test::TrackedFile ref = run_file(input, "reference", batch, 0, tmp);
      for (const int threads : kThreads) {
        const std::string what = name + " batch " + std::to_string(batch) + " threads " + std::to_string(threads);
        SCOPED_TRACE(what);
        test::expect_same_outputs(ref, run_file(input, "tbb", batch, threads, tmp), "tbb", what);
      }
    }
  }
}

TEST(TbbIdentity, SimulatedScenariosManySeeds) {
  struct Case {
    const char* scenario;
    double seconds;
    std::uint64_t seeds;
  };
  const Case cases[] = {{"powerline-flight", 1.5, 3}, {"dense-64", 0.3, 2}, {"texture-clutter", 0.3, 2},
                        {"rope-yaw", 0.5, 2},         {"parallel-pass", 1.0, 2}};
  int run = 0;
  for (const Case& c : cases) {
    for (std::uint64_t seed = 1; seed <= c.seeds; ++seed) {
      test::TempDir tmp;
      const std::string events = test::simulate_file(tmp, "sim.bin", c.scenario, c.seconds, seed);
      for (const std::size_t batch : {std::size_t{4096}, std::size_t{1000000}}) {
        const test::TrackedFile ref = run_file(events, "reference", batch, 0, tmp);
        const int threads = kThreads[run++ % 4];
        const std::string what = std::string(c.scenario) + " seed " + std::to_string(seed) + " batch " +
                                 std::to_string(batch) + " threads " + std::to_string(threads);
        SCOPED_TRACE(what);
        test::expect_same_outputs(ref, run_file(events, "tbb", batch, threads, tmp), "tbb", what);
      }
    }
  }
}

TEST(TbbIdentity, PipelinedShortStreams) {
  // run_track drives the tbb backend through the pipeline (decoding,
  // filtering ahead, tracking); short streams keep this quick under TSan.
  test::TempDir tmp;
  const std::string input =
      test::prefix_file(test::simulate_file(tmp, "sim.bin", "dense-64", 0.15), 60000, tmp, "short");
  for (const std::size_t batch : {std::size_t{4096}, std::size_t{70000}}) {
    const test::TrackedFile ref = run_file(input, "reference", batch, 0, tmp);
    EXPECT_GT(std::stoull(ref.summary.at("clusters_created")), 10u);
    for (const int threads : {2, 3, 8}) {
      const std::string what = "batch " + std::to_string(batch) + " threads " + std::to_string(threads);
      SCOPED_TRACE(what);
      test::expect_same_outputs(ref, run_file(input, "tbb", batch, threads, tmp), "tbb", what);
    }
  }
}

TEST(TbbIdentity, PipelinedReaderErrorIsTheReferences) {
  // A bad record deep in the file (x outside the sensor, 150,000 events in):
  // the decoding stage's error reaches the caller as the reference's
  // InputError, with every thread count.
  test::TempDir tmp;
  const std::string input =
      test::prefix_file(test::simulate_file(tmp, "sim.bin", "powerline-flight", 1.5), 150000, tmp, "bad");
  test::append_record_outside_the_sensor(input);
  const auto message = [&](const std::string& backend, int threads) {
    try {
      run_file(input, backend, 4096, threads, tmp);
    } catch (const io::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string want = message("reference", 0);
  EXPECT_NE(want.find("outside the"), std::string::npos) << want;
  for (const int threads : kThreads) EXPECT_EQ(message("tbb", threads), want) << "threads " << threads;
}

// A live input's batches: sizes cycling through `sizes` (a trickle, then bursts).
class SizedBatches final : public BatchSource {
 public:
  SizedBatches(const EventBatch& s, std::vector<std::size_t> sizes) : s_(s), sizes_(std::move(sizes)) {}
  bool next_batch(EventBatch& out, std::size_t max_events) override {
    out.clear();
    const std::size_t n = std::min({sizes_[k_++ % sizes_.size()], max_events, s_.size() - at_});
    for (std::size_t i = 0; i < n; ++i) out.push_back(s_[at_ + i]);
    at_ += n;
    return n > 0;
  }

 private:
  const EventBatch& s_;
  std::vector<std::size_t> sizes_;
  std::size_t k_ = 0, at_ = 0;
};

TEST(TbbIdentity, ATrickleIsReadOnTheCallingThreadWithTheSameBytes) {
  // Batches of a few hundred events (a live input at a low rate) are read
  // and filtered on the calling thread, larger ones ahead on a worker; the
  // bytes are the reference's either way and the count says which ran.
  test::TempDir tmp;
  const test::LoadedEvents sim = test::simulate_events(tmp, "sim.bin", "powerline-flight", 0.4, 3);
  const Params p;
  const auto ref = test::run_stream(sim.events, sim.sensor, p, std::make_unique<ReferenceBackend>(sim.sensor, p), 4096);
  struct Case {
    std::vector<std::size_t> sizes;
    std::size_t trickle_events;
  };
  for (const Case& c : {Case{{300}, 2048}, Case{{300, 5000, 7, 1, 2047, 2048, 60000}, 2048}, Case{{300}, 0}}) {
    for (const int threads : {2, 3}) {
      TbbOptions to;
      to.guard.enabled = false;  // the parallel path, whatever the machine's load
      to.threads = threads;
      to.trickle_events = c.trickle_events;
      auto owned = std::make_unique<TbbBackend>(sim.sensor, p, to);
      TbbBackend& backend = *owned;
      test::Capture cap;
      Tracker tr(sim.sensor, p, std::move(owned), &cap, 4096);
      SizedBatches source(sim.events, c.sizes);
      backend.feed(source, 65536, [&](const EventBatch& b) { tr.push(b); });
      tr.finish();
      const std::string what = "sizes[0] " + std::to_string(c.sizes[0]) + " of " + std::to_string(c.sizes.size()) +
                               ", trickle below " + std::to_string(c.trickle_events) + ", threads " + std::to_string(threads);
      EXPECT_TRUE(cap.labels == ref.first) << what << ": labels differ";
      EXPECT_TRUE(cap.tracks == ref.second) << what << ": tracks differ";
      // The batches tracked that were small (each is followed by one read here).
      SizedBatches count(sim.events, c.sizes);
      EventBatch b;
      std::uint64_t small = 0;
      while (count.next_batch(b, 65536)) small += b.size() < c.trickle_events ? 1 : 0;
      EXPECT_EQ(backend.counters().trickle_batches, small) << what;
      if (c.trickle_events > 0) {
        EXPECT_GT(small, c.sizes.size() == 1 ? 100u : 5u) << what;
      }
    }
  }
}

TEST(TbbIdentity, SoloStretchesGiveTheReferencesBytes) {
  // The contention guard switches between the parallel path and the solo
  // one (the reference's match, filtering microbatch by microbatch, no
  // producer ahead) at batch boundaries, here on a script: contended 4
  // batches in 8, a core free again in the others. The bytes are the
  // reference's through the pipeline and through Tracker::push.
  test::TempDir tmp;
  for (const char* scenario : {"powerline-flight", "dense-64"}) {
    const test::LoadedEvents sim = test::simulate_events(tmp, "sim.bin", scenario, 0.4, 5);
    const Params p;
    const auto ref = test::run_stream(sim.events, sim.sensor, p, std::make_unique<ReferenceBackend>(sim.sensor, p), 4096);
    const std::vector<std::size_t> sizes = {3000, 300, 5000, 2500, 1, 4096};
    const auto options = [](int threads) {
      TbbOptions to;
      to.threads = threads;
      to.guard.idle_window_ns = 20'000'000;
      auto script = std::make_shared<test::ScriptedContention>(10'000'000);
      script->auto_step = true;  // one 10 ms period per batch
      script->core_count = 8;
      script->delay_share = [](int period) { return (period / 4) % 2 == 1 ? 0.9 : 0.0; };
      script->free_cores = [](int period) { return (period / 4) % 2 == 1 ? 0.0 : 8.0; };
      to.contention_source = script;
      return to;
    };
    SizedBatches count(sim.events, sizes);
    EventBatch b;
    std::uint64_t batches = 0;
    while (count.next_batch(b, 65536)) ++batches;
    for (const int threads : {2, 3}) {
      const std::string what = std::string(scenario) + ", threads " + std::to_string(threads);
      {
        auto owned = std::make_unique<TbbBackend>(sim.sensor, p, options(threads));
        TbbBackend& backend = *owned;
        test::Capture cap;
        Tracker tr(sim.sensor, p, std::move(owned), &cap, 4096);
        SizedBatches source(sim.events, sizes);
        backend.feed(source, 65536, [&](const EventBatch& batch) { tr.push(batch); });
        tr.finish();
        EXPECT_TRUE(cap.labels == ref.first) << what << ", pipeline: labels differ";
        EXPECT_TRUE(cap.tracks == ref.second) << what << ", pipeline: tracks differ";
        EXPECT_GT(backend.counters().solo_batches, batches / 4) << what;
        EXPECT_LT(backend.counters().solo_batches, batches * 3 / 4) << what << ", of " << batches;
      }
      {
        auto owned = std::make_unique<TbbBackend>(sim.sensor, p, options(threads));
        TbbBackend& backend = *owned;
        test::Capture cap;
        Tracker tr(sim.sensor, p, std::move(owned), &cap, 4096);
        SizedBatches source(sim.events, sizes);
        while (source.next_batch(b, 65536)) tr.push(b);
        tr.finish();
        EXPECT_TRUE(cap.labels == ref.first) << what << ", push: labels differ";
        EXPECT_TRUE(cap.tracks == ref.second) << what << ", push: tracks differ";
        EXPECT_GT(backend.counters().solo_batches, batches / 4) << what;
      }
    }
  }
}

// In-memory runs (Tracker::push, no pipeline): every label and track row.
using test::run_stream;

// Without a label observer the commit sums the rejected events of a chunk
// and commits them at once: every count must still be the reference's (the
// runs above all record labels).
TEST(TbbIdentity, CountsWithoutLabels) {
  test::TempDir tmp;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const test::LoadedEvents sim =
        test::simulate_events(tmp, "sim.bin", seed % 2 ? "dense-64" : "powerline-flight", seed % 2 ? 0.2 : 0.5, seed);
    const EventBatch& s = sim.events;
    const SensorSize sensor = sim.sensor;
    const Params p;
    const std::size_t batch = kBatchSizes[seed % 4];
    Tracker ref(sensor, p, std::make_unique<ReferenceBackend>(sensor, p), nullptr, batch);
    ref.push(s);
    ref.finish();
    const CoreCounts& want = ref.core().counts();
    ASSERT_GT(want.by_label[static_cast<int>(Label::Filtered)], 1000u);
    ASSERT_GT(want.by_label[static_cast<int>(Label::Line)], 1000u);
    for (const int threads : kThreads) {
      TbbOptions to;
      to.guard.enabled = false;  // the parallel path, whatever the machine's load
      to.threads = threads;
      to.helper_min_events = seed % 2 ? 0 : 2048;  // with and without helpers matching chunks
      Tracker got(sensor, p, std::make_unique<TbbBackend>(sensor, p, to), nullptr, batch);
      got.push(s);
      got.finish();
      const CoreCounts& c = got.core().counts();
      const std::string what = "seed " + std::to_string(seed) + " threads " + std::to_string(threads);
      EXPECT_EQ(c.events, want.events) << what;
      for (int l = 0; l < 5; ++l) EXPECT_EQ(c.by_label[l], want.by_label[l]) << what << " label " << l;
      EXPECT_EQ(c.clusters_created, want.clusters_created) << what;
      EXPECT_EQ(c.lines_created, want.lines_created) << what;
      EXPECT_EQ(c.ids_given, want.ids_given) << what;
    }
  }
}

TEST(TbbIdentity, SyntheticLinesManySeedsParametersAndOptions) {
  std::size_t tracks_seen = 0;
  for (std::uint64_t seed = 1; seed <= 32; ++seed) {
    const test::SynthOptions so = test::synth_options(3 + static_cast<int>(seed % 6), 250000);
    const EventBatch s = test::synth_stream(seed, so);
    Params p;
    if (seed % 3 == 1) p.hibernation = false;
    if (seed % 4 == 2) p.refit_interval_us = 2500, p.check_interval_us = 10000;
    if (seed % 5 == 3) p.output_initializing = true, p.flush_final_check = true;
    const std::size_t batch = kBatchSizes[seed % 4];
    const std::size_t push = seed % 2 ? 65536 : 999;  // also input batches that cut microbatches
    // Small tiles, cells and chunks, and grid rebuilds after every new
    // object or never: other schedules of the same verdicts.
    TbbOptions to;
    to.guard.enabled = false;  // the parallel path, whatever the machine's load
    to.threads = kThreads[(seed / 4) % 4];
    to.tile_px = std::array{32, 5, 1, 300}[seed % 4];
    to.cell_px = std::array{16, 3, 1, 1000}[(seed / 2) % 4];
    to.chunk = std::array<std::size_t, 4>{1024, 1, 13, 100000}[(seed / 3) % 4];
    to.max_new_objects = std::array<std::size_t, 3>{32, 0, 1000000}[seed % 3];
    // The filter on tiles or in one pass; the ticks' per-line work on the
    // arena always or only when large.
    to.tile_filter_min_threads = std::array{8, 1, 1000}[(seed / 5) % 3];
    to.loop_min_work = std::array<std::uint64_t, 2>{0, 16384}[(seed / 2) % 2];
    to.helper_min_events = std::array<std::size_t, 2>{0, 2048}[(seed / 8) % 2];  // helpers also in short microbatches
    const auto ref = run_stream(s, so.sensor, p, std::make_unique<ReferenceBackend>(so.sensor, p), batch, push);
    const auto tbb = run_stream(s, so.sensor, p, std::make_unique<TbbBackend>(so.sensor, p, to), batch, push);
    EXPECT_TRUE(ref.first == tbb.first) << "labels differ, seed " << seed;
    EXPECT_TRUE(ref.second == tbb.second) << "tracks differ, seed " << seed;
    tracks_seen += std::count(ref.second.begin(), ref.second.end(), '\n');
  }
  EXPECT_GT(tracks_seen, 20u) << "the synthetic streams must produce tracks, or the test proves little";
}

TEST(TbbIdentity, ParallelChecksOnManyLines) {
  // dense-64: dozens of lines at every tick, so the fits, runs, trims and
  // extents run on the arena's threads (loop_min_work 0: every tick), with
  // both filters; the bytes must stay the reference's.
  test::TempDir tmp;
  const test::LoadedEvents dense = test::simulate_events(tmp, "dense.bin", "dense-64", 0.3);
  const EventBatch& s = dense.events;
  const SensorSize sensor = dense.sensor;
  // Two thread counts per preset keep this short under TSan.
  for (const char* preset : {"paper", "robust"}) {
    const Params p = preset_params(preset);
    const auto ref = run_stream(s, sensor, p, std::make_unique<ReferenceBackend>(sensor, p), 4096, 65536);
    EXPECT_GT(std::count(ref.second.begin(), ref.second.end(), '\n'), 200);
    for (const int threads : std::string(preset) == "paper" ? std::array{1, 2} : std::array{3, 8}) {
      TbbOptions to;
      to.guard.enabled = false;  // the parallel path, whatever the machine's load
      to.threads = threads;
      to.loop_min_work = 0;
      to.helper_min_events = 0;
      to.tile_filter_min_threads = threads % 2 ? 1 : 8;
      const auto tbb = run_stream(s, sensor, p, std::make_unique<TbbBackend>(sensor, p, to), 4096, 65536);
      EXPECT_TRUE(ref.first == tbb.first) << preset << ", threads " << threads << ": labels differ";
      EXPECT_TRUE(ref.second == tbb.second) << preset << ", threads " << threads << ": tracks differ";
    }
  }
}

TEST(TbbIdentity, NewObjectsInsideMicrobatchesAreTested) {
  // One microbatch per tick interval and no grid rebuilds inside it: the
  // commit must find clusters and lines created earlier in the same
  // microbatch, or the labels would differ.
  const test::SynthOptions so = test::synth_options(12, 600000);
  const EventBatch s = test::synth_stream(77, so);
  Params p;
  TbbOptions to;
  to.guard.enabled = false;  // the parallel path, whatever the machine's load
  to.threads = 2;
  to.max_new_objects = 1000000;
  auto backend = std::make_unique<TbbBackend>(so.sensor, p, to);
  const TbbBackend* tb = backend.get();
  std::uint64_t new_object_tests = 0, clusters_created = 0;
  const auto tbb = run_stream(s, so.sensor, p, std::move(backend), 1 << 20, test::kWholeStream, [&](const Tracker& tr) {
    new_object_tests = tb->counters().new_object_tests;
    clusters_created = tr.core().counts().clusters_created;
  });
  const auto ref = run_stream(s, so.sensor, p, std::make_unique<ReferenceBackend>(so.sensor, p), 1 << 20, 1 << 20);
  EXPECT_TRUE(ref.first == tbb.first);
  EXPECT_TRUE(ref.second == tbb.second);
  EXPECT_GT(new_object_tests, 200u);  // of the new objects listed in the events' cells
  EXPECT_GT(clusters_created, 20u);
}

}  // namespace
}  // namespace pltrack
