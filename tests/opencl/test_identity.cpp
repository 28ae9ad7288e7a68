// Whole-stream identity: the opencl backend gives the same bytes as the
// reference backend (tracks CSV, labels CSV, summary members other than
// timing and the backend's name / own figures) on every shared recording the
// readers can open, on simulated and synthetic streams over many seeds, and
// for microbatch sizes 1, 7, 4096 and 1,000,000.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <tuple>

#include "host/opencl_backend.hpp"
#include "opencl_support.hpp"
#include "reference/reference_backend.hpp"
#include "tests/support/event_files.hpp"
#include "tests/support/test_data.hpp"
#include "tests/support/tracker_run.hpp"

namespace pltrack {
namespace {

const std::size_t kBatchSizes[] = {1, 7, 4096, 1000000};

// Expects byte-identical outputs; returns the opencl run's members.
std::map<std::string, std::string> expect_identical_file(const std::string& input, std::size_t batch,
                                                         const std::string& what, const test::TempDir& tmp,
                                                         const Params& params = {},
                                                         const BackendOptions& backend_options = {}) {
  const test::TrackedFile ref = test::track_file(input, "reference", batch, tmp, params, {}, true);
  BackendOptions device = backend_options;
  device.opencl_async_start = false;  // the device from the first event (tests/opencl/test_start.cpp: the hand-over)
  const test::TrackedFile ocl = test::track_file(input, "opencl", batch, tmp, params, device, true);
  test::expect_same_outputs(ref, ocl, "opencl", what);
  return ocl.all;
}

TEST(OpenClIdentity, EverySharedRecordingEveryBatchSize) {
  PLTRACK_REQUIRE_OPENCL(rt);
  PLTRACK_REQUIRE_DATA("davis346_apriltag.txt");
  const std::vector<std::string> files = test::readable_shared_files();
  ASSERT_GE(files.size(), 6u) << "the text recordings at least must be readable";
  test::TempDir tmp;
  for (const std::string& f : files) {
    const std::string name = std::filesystem::path(f).filename().string();
    for (const std::size_t batch : kBatchSizes) {
      // One microbatch (one kernel launch) per event or seven: a prefix
      // keeps the run short; larger batches run the whole recording.
      std::string input = f;
      if (batch == 1) input = test::prefix_file(f, 8000, tmp, "prefix");
      if (batch == 7) input = test::prefix_file(f, 40000, tmp, "prefix");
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
      const std::string events = test::simulate_file(tmp, "sim.bin", c.scenario, c.seconds, seed);
      for (const std::size_t batch : {std::size_t{4096}, std::size_t{1000000}}) {
        const std::string what = std::string(c.scenario) + " seed " + std::to_string(seed) + " batch " +
                                 std::to_string(batch) + " preset " + preset;
        SCOPED_TRACE(what);
        expect_identical_file(events, batch, what, tmp, preset_params(preset));
        BackendOptions kernel;  // and every microbatch by the match kernel
        kernel.opencl_match_min = 0;
        expect_identical_file(events, batch, what + " kernel matching", tmp, preset_params(preset), kernel);
      }
    }
  }
}

// In-memory runs of the synthetic generator: every label and track row.
using test::run_stream;

TEST(OpenClIdentity, SyntheticLinesManySeedsAndParameters) {
  PLTRACK_REQUIRE_OPENCL(rt);
  std::size_t tracks_seen = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const test::SynthOptions so = test::synth_options(3 + static_cast<int>(seed % 6), 250000);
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

struct PathRun {
  std::string labels, tracks;
  opencl::OpenClCounters counters;
};

PathRun run_paths(const EventBatch& s, SensorSize sensor, const Params& p, const opencl::OpenClOptions& oo,
                  const std::shared_ptr<const opencl::Runtime>& rt, std::size_t batch, std::size_t push) {
  auto owned = std::make_unique<opencl::OpenClBackend>(rt, sensor, p, oo);
  const opencl::OpenClBackend& backend = *owned;
  PathRun out;
  std::tie(out.labels, out.tracks) = run_stream(s, sensor, p, std::move(owned), batch, push,
                                                [&](const Tracker&) { out.counters = backend.counters(); });
  return out;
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
  const test::LoadedEvents apriltag = test::read_events(test::data_file("davis346_apriltag.txt"), 1u << 30);
  const EventBatch& full = apriltag.events;
  const SensorSize sensor = apriltag.sensor;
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
      {"host matching, serial filter, pieces of 8192", never, FilterKernels::Serial, 64, 8192},
      {"kernel matching, serial filter, pieces of 7 (333)", 0, FilterKernels::Serial, 64, 7},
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


// Every compute-unit count (a sub-device of 1 .. all of the device's compute
// units, --opencl-compute-units) gives the reference's bytes, with each
// filter kernel set and both match paths; counts out of range are errors.
TEST(OpenClIdentity, EveryComputeUnitCountGivesTheReferenceBytes) {
  PLTRACK_REQUIRE_OPENCL(rt);
  using opencl::FilterKernels;
  test::TempDir tmp;
  const test::LoadedEvents sim =
      test::read_events(test::simulate_file(tmp, "sim.bin", "powerline-flight", 0.6, 1), 1u << 30);
  const EventBatch& s = sim.events;
  const SensorSize sensor = sim.sensor;
  const Params p;
  const auto ref = run_stream(s, sensor, p, std::make_unique<ReferenceBackend>(sensor, p), 4096, 4099);
  ASSERT_GT(s.size(), 10000u);
  ASSERT_GT(std::count(ref.second.begin(), ref.second.end(), '\n'), 0) << "the stream must produce tracks";
  const int units = static_cast<int>(rt->device().getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>());
  ASSERT_GE(units, 1);
  for (int k = 1; k <= units; ++k) {
    opencl::RuntimeOptions ro;
    ro.compute_units = k;
    const auto sub = std::make_shared<opencl::Runtime>(ro);
    EXPECT_EQ(sub->compute_units(), k);
    EXPECT_EQ(static_cast<int>(sub->device().getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>()), k);
    for (const FilterKernels kernels : {FilterKernels::Serial, FilterKernels::Tiles, FilterKernels::Events}) {
      for (const std::size_t match_min : {opencl::OpenClOptions::kNeverKernel, std::size_t{0}}) {
        opencl::OpenClOptions oo;
        oo.match_min_events = match_min;
        oo.filter_piece = 1000;
        oo.filter_layout = opencl::FilterLayout{kernels, 16, 256, 1};
        const std::string what = "compute units " + std::to_string(k) + ", filter " +
                                 std::to_string(static_cast<int>(kernels)) + ", match_min " +
                                 (match_min == 0 ? "0" : "never");
        const PathRun r = run_paths(s, sensor, p, oo, sub, 4096, 4099);
        EXPECT_TRUE(r.labels == ref.first) << what << ": labels differ";
        EXPECT_TRUE(r.tracks == ref.second) << what << ": tracks differ";
        if (match_min == 0) {
          EXPECT_GT(r.counters.match_launches, 0u) << what;
        }
      }
    }
  }
  opencl::RuntimeOptions too_many;
  too_many.compute_units = units + 1;
  EXPECT_THROW(opencl::Runtime{too_many}, std::runtime_error);
  EXPECT_THROW(opencl::partition_device(rt->device(), 0), std::runtime_error);
}

}  // namespace
}  // namespace pltrack
