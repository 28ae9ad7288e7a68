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

#include "io/input_error.hpp"
#include "io/reader.hpp"
#include "io/writer.hpp"
#include "pipeline/recorder.hpp"
#include "pipeline/track_run.hpp"
#include "reference/reference_backend.hpp"
#include "sim/sim_run.hpp"
#include "tbb/tbb_backend.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/synth.hpp"
#include "tests/support/test_data.hpp"
#include "tracker/tracker.hpp"

namespace pltrack {
namespace {

const std::size_t kBatchSizes[] = {1, 7, 4096, 1000000};
const int kThreads[] = {1, 2, 3, 8};

struct RunOutput {
  std::string tracks, labels;
  std::map<std::string, std::string> summary;  // without the members that name the backend or measure time
  std::map<std::string, std::string> all;
};

RunOutput run_file(const std::string& input, const std::string& backend, std::size_t batch, int threads,
                   const test::TempDir& tmp) {
  static const std::set<std::string> ignored = {"backend", "wall_s", "events_per_s"};
  TrackOptions o;
  o.input = input;
  o.backend = backend;
  o.batch = batch;
  o.backend_options.threads = threads;
  o.tracks_path = tmp.file("tracks-" + backend + ".csv");
  o.labels_path = tmp.file("labels-" + backend + ".csv");
  const TrackFigures f = run_track(o);
  RunOutput out;
  out.tracks = test::read_file(o.tracks_path);
  out.labels = test::read_file(o.labels_path);
  out.all = test::json_members(f.summary_json);
  for (const auto& [k, v] : out.all) {
    if (!ignored.count(k)) out.summary[k] = v;
  }
  return out;
}

void expect_same(const RunOutput& ref, const RunOutput& tbb, const std::string& what) {
  EXPECT_EQ(tbb.all.at("backend"), "\"tbb\"");
  EXPECT_TRUE(ref.tracks == tbb.tracks) << what << ": tracks CSV differs (" << ref.tracks.size() << " vs "
                                        << tbb.tracks.size() << " bytes)";
  if (ref.labels != tbb.labels) {
    std::size_t line = 0, i = 0;
    while (i < ref.labels.size() && i < tbb.labels.size() && ref.labels[i] == tbb.labels[i]) line += ref.labels[i++] == '\n';
    ADD_FAILURE() << what << ": labels CSV differs from line " << line + 1;
  }
  for (const auto& [k, v] : ref.summary) {
    const auto it = tbb.summary.find(k);
    if (it == tbb.summary.end()) {
      ADD_FAILURE() << what << ": summary member " << k << " missing";
    } else {
      EXPECT_EQ(it->second, v) << what << ": summary member " << k;
    }
  }
}

// The first n events of a file, as a pltrack binary file.
std::string prefix_file(const std::string& input, std::size_t n, const test::TempDir& tmp, const std::string& name) {
  auto r = io::open_events(input);
  const std::string out = tmp.file(name + ".bin");
  auto w = io::open_writer(out, r->sensor());
  EventBatch b;
  std::size_t left = n;
  while (left > 0 && r->next_batch(b, std::min<std::size_t>(left, 65536))) {
    w->write(b);
    left -= b.size();
  }
  w->finish();
  return out;
}

std::vector<std::string> readable_shared_files() {
  std::vector<std::string> files;
  if (!std::filesystem::exists(test::data_dir())) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(test::data_dir())) {
    if (!entry.is_regular_file()) continue;
    try {
      auto r = io::open_events(entry.path().string());
      EventBatch b;
      while (r->next_batch(b, 1 << 16)) {
      }
      files.push_back(entry.path().string());
    } catch (const std::exception&) {
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(TbbIdentity, EverySharedRecordingEveryBatchSizeAndThreadCount) {
  PLTRACK_REQUIRE_DATA("davis346_apriltag.txt");
  const std::vector<std::string> files = readable_shared_files();
  ASSERT_GE(files.size(), 6u) << "the text recordings at least must be readable";
  test::TempDir tmp;
  for (const std::string& f : files) {
    const std::string name = std::filesystem::path(f).filename().string();
    for (const std::size_t batch : kBatchSizes) {
      // Microbatches of one or seven events: a prefix keeps the run short.
      std::string input = f;
      if (batch == 1) input = prefix_file(f, 8000, tmp, "prefix");
      if (batch == 7) input = prefix_file(f, 40000, tmp, "prefix");
      const RunOutput ref = run_file(input, "reference", batch, 0, tmp);
      for (const int threads : kThreads) {
        const std::string what = name + " batch " + std::to_string(batch) + " threads " + std::to_string(threads);
        SCOPED_TRACE(what);
        expect_same(ref, run_file(input, "tbb", batch, threads, tmp), what);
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
      sim::SimRunOptions so;
      so.scenario = c.scenario;
      so.seed = seed;
      so.duration_s = c.seconds;
      so.events_path = tmp.file("sim.bin");
      sim::simulate_files(so);
      for (const std::size_t batch : {std::size_t{4096}, std::size_t{1000000}}) {
        const RunOutput ref = run_file(so.events_path, "reference", batch, 0, tmp);
        const int threads = kThreads[run++ % 4];
        const std::string what = std::string(c.scenario) + " seed " + std::to_string(seed) + " batch " +
                                 std::to_string(batch) + " threads " + std::to_string(threads);
        SCOPED_TRACE(what);
        expect_same(ref, run_file(so.events_path, "tbb", batch, threads, tmp), what);
      }
    }
  }
}

TEST(TbbIdentity, PipelinedShortStreams) {
  // run_track drives the tbb backend through the pipeline (decoding,
  // filtering ahead, tracking); short streams keep this quick under TSan.
  test::TempDir tmp;
  sim::SimRunOptions so;
  so.scenario = "dense-64";
  so.duration_s = 0.15;
  so.events_path = tmp.file("sim.bin");
  sim::simulate_files(so);
  const std::string input = prefix_file(so.events_path, 60000, tmp, "short");
  for (const std::size_t batch : {std::size_t{4096}, std::size_t{70000}}) {
    const RunOutput ref = run_file(input, "reference", batch, 0, tmp);
    EXPECT_GT(std::stoull(ref.summary.at("clusters_created")), 10u);
    for (const int threads : {2, 3, 8}) {
      const std::string what = "batch " + std::to_string(batch) + " threads " + std::to_string(threads);
      SCOPED_TRACE(what);
      expect_same(ref, run_file(input, "tbb", batch, threads, tmp), what);
    }
  }
}

TEST(TbbIdentity, PipelinedReaderErrorIsTheReferences) {
  // A bad record deep in the file (x outside the sensor, 150,000 events in):
  // the decoding stage's error reaches the caller as the reference's
  // InputError, with every thread count.
  test::TempDir tmp;
  sim::SimRunOptions so;
  so.scenario = "powerline-flight";
  so.duration_s = 1.5;
  so.events_path = tmp.file("sim.bin");
  sim::simulate_files(so);
  const std::string input = prefix_file(so.events_path, 150000, tmp, "bad");
  {
    std::ofstream out(input, std::ios::binary | std::ios::app);
    const std::uint64_t w = (std::uint64_t{2000000} & 0xFFFFFFFFFFull) | (std::uint64_t{4000} << 40) | (std::uint64_t{10} << 52);
    for (int i = 0; i < 8; ++i) out.put(static_cast<char>(w >> (8 * i)));
  }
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

// In-memory runs (Tracker::push, no pipeline): every label and track row.
class Capture final : public TrackerObserver {
 public:
  void on_label(std::uint64_t index, Label label, std::int64_t object) override {
    labels += std::to_string(index) + ',' + label_name(label) + ',' + std::to_string(object) + '\n';
  }
  void on_track(const TrackRow& r) override { append_track_csv(tracks, r); }
  std::string labels, tracks;
};

std::pair<std::string, std::string> run_stream(const EventBatch& s, SensorSize sensor, const Params& p,
                                               std::unique_ptr<Backend> backend, std::size_t batch, std::size_t push) {
  Capture cap;
  Tracker tr(sensor, p, std::move(backend), &cap, batch);
  for (std::size_t b = 0; b < s.size(); b += push) {
    EventBatch part;
    for (std::size_t i = b; i < std::min(s.size(), b + push); ++i) part.push_back(s[i]);
    tr.push(part);
  }
  tr.finish();
  return {cap.labels, cap.tracks};
}

TEST(TbbIdentity, SyntheticLinesManySeedsParametersAndOptions) {
  std::size_t tracks_seen = 0;
  for (std::uint64_t seed = 1; seed <= 32; ++seed) {
    test::SynthOptions so;
    so.lines = 3 + static_cast<int>(seed % 6);
    so.duration_us = 250000;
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
  sim::SimRunOptions so;
  so.scenario = "dense-64";
  so.duration_s = 0.3;
  so.events_path = tmp.file("dense.bin");
  sim::simulate_files(so);
  auto r = io::open_events(so.events_path);
  EventBatch s, b;
  while (r->next_batch(b, 1 << 16)) {
    for (std::size_t i = 0; i < b.size(); ++i) s.push_back(b[i]);
  }
  // Two thread counts per preset keep this short under TSan.
  for (const char* preset : {"paper", "robust"}) {
    const Params p = preset_params(preset);
    const auto ref = run_stream(s, r->sensor(), p, std::make_unique<ReferenceBackend>(r->sensor(), p), 4096, 65536);
    EXPECT_GT(std::count(ref.second.begin(), ref.second.end(), '\n'), 200);
    for (const int threads : std::string(preset) == "paper" ? std::array{1, 2} : std::array{3, 8}) {
      TbbOptions to;
      to.threads = threads;
      to.loop_min_work = 0;
      to.helper_min_events = 0;
      to.tile_filter_min_threads = threads % 2 ? 1 : 8;
      const auto tbb = run_stream(s, r->sensor(), p, std::make_unique<TbbBackend>(r->sensor(), p, to), 4096, 65536);
      EXPECT_TRUE(ref.first == tbb.first) << preset << ", threads " << threads << ": labels differ";
      EXPECT_TRUE(ref.second == tbb.second) << preset << ", threads " << threads << ": tracks differ";
    }
  }
}

TEST(TbbIdentity, NewObjectsInsideMicrobatchesAreTested) {
  // One microbatch per tick interval and no grid rebuilds inside it: the
  // commit must find clusters and lines created earlier in the same
  // microbatch, or the labels would differ.
  test::SynthOptions so;
  so.lines = 12;
  so.duration_us = 600000;
  const EventBatch s = test::synth_stream(77, so);
  Params p;
  TbbOptions to;
  to.threads = 2;
  to.max_new_objects = 1000000;
  auto backend = std::make_unique<TbbBackend>(so.sensor, p, to);
  const TbbBackend* tb = backend.get();
  Capture cap;
  Tracker tr(so.sensor, p, std::move(backend), &cap, 1 << 20);
  tr.push(s);
  tr.finish();
  const auto ref = run_stream(s, so.sensor, p, std::make_unique<ReferenceBackend>(so.sensor, p), 1 << 20, 1 << 20);
  EXPECT_TRUE(ref.first == cap.labels);
  EXPECT_TRUE(ref.second == cap.tracks);
  EXPECT_GT(tb->counters().new_object_tests, 200u);  // of the new objects listed in the events' cells
  EXPECT_GT(tr.core().counts().clusters_created, 20u);
}

}  // namespace
}  // namespace pltrack
