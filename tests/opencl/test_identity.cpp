// Whole-stream identity: the opencl backend gives the same bytes as the
// reference backend (tracks CSV, labels CSV, summary members other than
// timing and the backend's name / own figures) on every shared recording the
// readers can open, on simulated and synthetic streams over many seeds, and
// for microbatch sizes 1, 7, 4096 and 1,000,000.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "host/opencl_backend.hpp"
#include "io/reader.hpp"
#include "io/writer.hpp"
#include "opencl_support.hpp"
#include "pipeline/recorder.hpp"
#include "pipeline/track_run.hpp"
#include "reference/reference_backend.hpp"
#include "tracker/tracker.hpp"
#include "sim/sim_run.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack {
namespace {

const std::size_t kBatchSizes[] = {1, 7, 4096, 1000000};

// Members only one backend has, or that measure time.
bool ignored_member(const std::string& key) {
  static const std::set<std::string> reference_side = {"backend", "wall_s", "events_per_s"};
  return reference_side.count(key) > 0;
}

struct RunOutput {
  std::string tracks, labels;
  std::map<std::string, std::string> summary;
  std::map<std::string, std::string> all;  // with the backend's own members
};

RunOutput run_file(const std::string& input, const std::string& backend, std::size_t batch, const test::TempDir& tmp,
                   const Params& params = {}, const BackendOptions& backend_options = {}) {
  TrackOptions o;
  o.input = input;
  o.backend = backend;
  o.backend_options = backend_options;
  o.batch = batch;
  o.params = params;
  o.tracks_path = tmp.file("tracks-" + backend + ".csv");
  o.labels_path = tmp.file("labels-" + backend + ".csv");
  o.summary_path = tmp.file("summary-" + backend + ".json");
  const TrackFigures f = run_track(o);
  RunOutput out;
  out.tracks = test::read_file(o.tracks_path);
  out.labels = test::read_file(o.labels_path);
  out.all = test::json_members(f.summary_json);
  for (const auto& [k, v] : out.all) {
    if (!ignored_member(k)) out.summary[k] = v;
  }
  return out;
}

// Expects byte-identical outputs; returns the opencl run's members.
std::map<std::string, std::string> expect_identical_file(const std::string& input, std::size_t batch,
                                                         const std::string& what, const test::TempDir& tmp,
                                                         const Params& params = {},
                                                         const BackendOptions& backend_options = {}) {
  const RunOutput ref = run_file(input, "reference", batch, tmp, params);
  const RunOutput ocl = run_file(input, "opencl", batch, tmp, params, backend_options);
  EXPECT_EQ(ocl.all.at("backend"), "\"opencl\"");
  EXPECT_TRUE(ref.tracks == ocl.tracks) << what << ": tracks CSV differs (" << ref.tracks.size() << " vs "
                                        << ocl.tracks.size() << " bytes)";
  if (ref.labels != ocl.labels) {
    std::size_t line = 0, i = 0;
    while (i < ref.labels.size() && i < ocl.labels.size() && ref.labels[i] == ocl.labels[i]) line += ref.labels[i++] == '\n';
    ADD_FAILURE() << what << ": labels CSV differs from line " << line + 1;
  }
  for (const auto& [k, v] : ref.summary) {
    const auto it = ocl.summary.find(k);
    if (it == ocl.summary.end()) {
      ADD_FAILURE() << what << ": summary member " << k << " missing";
    } else {
      EXPECT_EQ(it->second, v) << what << ": summary member " << k;
    }
  }
  return ocl.all;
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
      // Whatever the readers of this build can read to the end.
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

TEST(OpenClIdentity, EverySharedRecordingEveryBatchSize) {
  PLTRACK_REQUIRE_OPENCL(rt);
  PLTRACK_REQUIRE_DATA("davis346_apriltag.txt");
  const std::vector<std::string> files = readable_shared_files();
  ASSERT_GE(files.size(), 6u) << "the text recordings at least must be readable";
  test::TempDir tmp;
  for (const std::string& f : files) {
    const std::string name = std::filesystem::path(f).filename().string();
    for (const std::size_t batch : kBatchSizes) {
      // One microbatch (one kernel launch) per event or seven: a prefix
      // keeps the run short; larger batches run the whole recording.
      std::string input = f;
      if (batch == 1) input = prefix_file(f, 8000, tmp, "prefix");
      if (batch == 7) input = prefix_file(f, 40000, tmp, "prefix");
      SCOPED_TRACE(name + " batch " + std::to_string(batch));
      expect_identical_file(input, batch, name + " batch " + std::to_string(batch), tmp);
      if (batch >= 4096) {  // the match kernel too (a CPU device matches on the host by default)
        BackendOptions kernel;
        kernel.opencl_match_min = 0;
        expect_identical_file(input, batch, name + " batch " + std::to_string(batch) + " kernel matching", tmp, {},
                              kernel);
      }
    }
  }
}

TEST(OpenClIdentity, AprilTagNeedsFewHostDecisions) {
  PLTRACK_REQUIRE_OPENCL(rt);
  PLTRACK_REQUIRE_DATA("davis346_apriltag.txt");
  test::TempDir tmp;
  // Every microbatch on the kernel path (a CPU device matches them on the
  // host by default): the kernels' own share of host decisions.
  BackendOptions bo;
  bo.opencl_match_min = 0;
  const auto m =
      expect_identical_file(test::data_file("davis346_apriltag.txt"), 1 << 16, "apriltag default batch", tmp, {}, bo);
  const double events = std::stod(m.at("events"));
  const double confirmations = std::stod(m.at("host_confirmations"));
  const double new_objects = std::stod(m.at("host_tests_new_objects"));
  EXPECT_GT(events, 500000);
  EXPECT_LT(confirmations, 0.01 * events);
  EXPECT_LT(new_objects, 0.01 * events);
  // The kernels do the work: one main launch per microbatch with events
  // that passed the filter, and launches for objects created inside them.
  EXPECT_GT(std::stod(m.at("match_launches")), 150);
  EXPECT_GT(std::stod(m.at("delta_launches")), 0);
}

TEST(OpenClIdentity, SimulatedScenariosManySeeds) {
  PLTRACK_REQUIRE_OPENCL(rt);
  struct Case {
    const char* scenario;
    double seconds;
    std::uint64_t seeds;
  };
  const Case cases[] = {{"powerline-flight", 1.5, 3}, {"dense-64", 0.3, 2}, {"texture-clutter", 0.3, 2},
                        {"rope-yaw", 0.5, 2},         {"parallel-pass", 1.0, 2}, {"reversal", 1.5, 2},
                        {"fast-turn", 1.0, 1}};
  for (const Case& c : cases) {
    for (std::uint64_t seed = 1; seed <= c.seeds; ++seed) {
      // Every preset on every stream: the extensions live in the shared
      // commit and ticks, and must not move a verdict.
      const char* preset = seed % 2 ? "robust" : "paper";
      test::TempDir tmp;
      sim::SimRunOptions so;
      so.scenario = c.scenario;
      so.seed = seed;
      so.duration_s = c.seconds;
      so.events_path = tmp.file("sim.bin");
      sim::simulate_files(so);
      for (const std::size_t batch : {std::size_t{4096}, std::size_t{1000000}}) {
        const std::string what = std::string(c.scenario) + " seed " + std::to_string(seed) + " batch " +
                                 std::to_string(batch) + " preset " + preset;
        SCOPED_TRACE(what);
        expect_identical_file(so.events_path, batch, what, tmp, preset_params(preset));
        BackendOptions kernel;  // and every microbatch by the match kernel
        kernel.opencl_match_min = 0;
        expect_identical_file(so.events_path, batch, what + " kernel matching", tmp, preset_params(preset), kernel);
      }
    }
  }
}

// In-memory runs of the synthetic generator: every label and track row.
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

TEST(OpenClIdentity, SyntheticLinesManySeedsAndParameters) {
  PLTRACK_REQUIRE_OPENCL(rt);
  std::size_t tracks_seen = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    test::SynthOptions so;
    so.lines = 3 + static_cast<int>(seed % 6);
    so.duration_us = 250000;
    const EventBatch s = test::synth_stream(seed, so);
    Params p = preset_params(seed % 2 ? "robust" : "paper");
    if (seed % 3 == 1) p.hibernation = false;
    if (seed % 4 == 2) p.refit_interval_us = 2500, p.check_interval_us = 10000;
    if (seed % 5 == 3) p.output_initializing = true, p.flush_final_check = true;
    const std::size_t batch = kBatchSizes[seed % 4];
    const std::size_t push = seed % 2 ? 65536 : 999;  // also input batches that cut microbatches
    const auto ref = run_stream(s, so.sensor, p, std::make_unique<ReferenceBackend>(so.sensor, p), batch, push);
    const auto ocl = run_stream(s, so.sensor, p, std::make_unique<opencl::OpenClBackend>(rt, so.sensor, p), batch, push);
    EXPECT_TRUE(ref.first == ocl.first) << "labels differ, seed " << seed;
    EXPECT_TRUE(ref.second == ocl.second) << "tracks differ, seed " << seed;
    opencl::OpenClOptions kernel;  // every microbatch by the match kernel
    kernel.match_min_events = 0;
    const auto ock =
        run_stream(s, so.sensor, p, std::make_unique<opencl::OpenClBackend>(rt, so.sensor, p, kernel), batch, push);
    EXPECT_TRUE(ref.first == ock.first) << "labels differ, kernel matching, seed " << seed;
    EXPECT_TRUE(ref.second == ock.second) << "tracks differ, kernel matching, seed " << seed;
    tracks_seen += std::count(ref.second.begin(), ref.second.end(), '\n');
  }
  EXPECT_GT(tracks_seen, 20u) << "the synthetic streams must produce tracks, or the test proves little";
}

// The first n events of a file, in memory.
EventBatch load_prefix(const std::string& path, std::size_t n, SensorSize& sensor) {
  auto r = io::open_events(path);
  sensor = r->sensor();
  EventBatch all, b;
  while (all.size() < n && r->next_batch(b, std::min<std::size_t>(n - all.size(), 65536))) {
    for (std::size_t i = 0; i < b.size(); ++i) all.push_back(b[i]);
  }
  return all;
}

struct PathRun {
  std::string labels, tracks;
  opencl::OpenClCounters counters;
};

PathRun run_paths(const EventBatch& s, SensorSize sensor, const Params& p, const opencl::OpenClOptions& oo,
                  const std::shared_ptr<const opencl::Runtime>& rt, std::size_t batch, std::size_t push) {
  Capture cap;
  auto owned = std::make_unique<opencl::OpenClBackend>(rt, sensor, p, oo);
  const opencl::OpenClBackend& backend = *owned;
  Tracker tr(sensor, p, std::move(owned), &cap, batch);
  for (std::size_t b = 0; b < s.size(); b += push) {
    EventBatch part;
    for (std::size_t i = b; i < std::min(s.size(), b + push); ++i) part.push_back(s[i]);
    tr.push(part);
  }
  tr.finish();
  return {cap.labels, cap.tracks, backend.counters()};
}

// Every way the backend can produce a verdict, on real events: microbatches
// matched on the host (MatchIndex) or by the kernel, or some of each (the
// threshold in between); the per-event and the per-tile filter kernels; the
// filter of a read chunk as one piece or many (pieces of one event
// included), so that match launches wait for the pieces they read while
// later pieces are still filtering. Every case must give the reference's
// labels and tracks, and each path must have run where it was asked to.
TEST(OpenClIdentity, EveryPathEveryBatchSize) {
  PLTRACK_REQUIRE_OPENCL(rt);
  PLTRACK_REQUIRE_DATA("davis346_apriltag.txt");
  using opencl::FilterKernels;
  using opencl::OpenClOptions;
  const Params p;
  SensorSize sensor;
  const EventBatch full = load_prefix(test::data_file("davis346_apriltag.txt"), 1u << 30, sensor);
  ASSERT_GT(full.size(), 500000u);
  struct Case {
    const char* name;
    std::size_t match_min;  // 0: every microbatch by the kernel; kNeverKernel: every one on the host
    FilterKernels kernels;
    int tile_px;
    std::size_t piece;  // 0: the read chunk as one piece
  };
  const std::size_t never = OpenClOptions::kNeverKernel;
  const Case cases[] = {
      {"kernel matching, per-event filter, one piece", 0, FilterKernels::Events, 32, 0},
      {"kernel matching, tile filter, pieces of 4096", 0, FilterKernels::Tiles, 64, 4096},
      {"host matching, tile filter, pieces of 7 (333)", never, FilterKernels::Tiles, 8, 7},
      {"host matching, per-event filter, pieces of 1 (333)", never, FilterKernels::Events, 32, 1},
      {"both, tile filter, pieces of 1000", 0, FilterKernels::Tiles, 16, 1000},  // match_min set per batch below
  };
  for (const std::size_t batch : kBatchSizes) {
    // One microbatch per event or per seven: a shorter prefix.
    const std::size_t n = batch == 1 ? 6000 : batch == 7 ? 20000 : full.size();
    EventBatch s;
    for (std::size_t i = 0; i < n; ++i) s.push_back(full[i]);
    const std::size_t push = batch == 1000000 ? 1000000 : 4099;  // input batches that cut microbatches
    const auto ref = run_stream(s, sensor, p, std::make_unique<ReferenceBackend>(sensor, p), batch, push);
    if (n == full.size()) {
      ASSERT_GT(std::count(ref.second.begin(), ref.second.end(), '\n'), 0) << "the prefix must produce tracks";
    }
    for (const Case& c : cases) {
      if (batch == 1 && c.piece == 1 && c.match_min == 0) continue;
      OpenClOptions oo;
      oo.match_min_events = c.match_min;
      const bool both = c.match_min == 0 && c.piece == 1000;
      // In between: microbatches hold up to `batch` filtered events (an
      // AprilTag tick interval about 2,000).
      if (both) oo.match_min_events = batch == 1 ? 1 : batch == 7 ? 4 : 1500;
      oo.filter_layout = opencl::FilterLayout{c.kernels, c.tile_px, 256, 1};
      // Pieces of one or seven events on the short prefixes; 333 on the whole recording.
      const std::size_t piece = c.piece == 0 ? static_cast<std::size_t>(-1) : c.piece < 100 && n == full.size() ? 333 : c.piece;
      oo.filter_piece = piece;
      const std::string what = std::string(c.name) + ", batch " + std::to_string(batch);
      SCOPED_TRACE(what);
      const PathRun r = run_paths(s, sensor, p, oo, rt, batch, push);
      EXPECT_TRUE(r.labels == ref.first) << what << ": labels differ";
      EXPECT_TRUE(r.tracks == ref.second) << what << ": tracks differ";
      const opencl::OpenClCounters& k = r.counters;
      if (c.match_min == never) {
        EXPECT_EQ(k.match_launches, 0u) << what;
        EXPECT_GT(k.host_matched_events, 0u) << what;
      } else if (!both) {
        EXPECT_EQ(k.host_matched_microbatches, 0u) << what;
        EXPECT_GT(k.match_launches, 0u) << what;
      } else if (batch != 1) {  // batch 1: a microbatch holds one filtered event at most
        EXPECT_GT(k.match_launches, 0u) << what;
        EXPECT_GT(k.host_matched_microbatches, 0u) << what;
      }
      EXPECT_GE(k.filter_pieces, piece >= n ? 1 : (n + piece - 1) / piece) << what;
    }
  }
}

TEST(OpenClIdentity, HostOnlyPolicyGivesTheSameBytes) {
  PLTRACK_REQUIRE_OPENCL(rt);
  // The two ways of covering objects created inside a microbatch (delta
  // launches, host tests) and the grid on or off must not change a verdict.
  test::SynthOptions so;
  so.lines = 8;
  const EventBatch s = test::synth_stream(77, so);
  Params p;
  const auto ref = run_stream(s, so.sensor, p, std::make_unique<ReferenceBackend>(so.sensor, p), 1 << 16, 1 << 16);
  for (const auto& [hits, grid] : {std::pair<std::size_t, bool>{0, true}, {1000000, true}, {4, false}}) {
    opencl::OpenClOptions oo;
    oo.host_hits_max = hits;
    oo.use_grid = grid;
    oo.match_min_events = 0;  // the policies are the kernel path's
    const auto ocl =
        run_stream(s, so.sensor, p, std::make_unique<opencl::OpenClBackend>(rt, so.sensor, p, oo), 1 << 16, 1 << 16);
    EXPECT_TRUE(ref.first == ocl.first) << "host_hits_max " << hits << " grid " << grid;
    EXPECT_TRUE(ref.second == ocl.second) << "host_hits_max " << hits << " grid " << grid;
  }
}

}  // namespace
}  // namespace pltrack
