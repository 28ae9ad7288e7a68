// OpenCL start-up off the critical path: the backend tracks on the host
// while the runtime comes up, then the device takes over at an input batch
// boundary with the filter's surfaces uploaded. Whatever the hand-over
// point, with every filter kernel set and both match paths, the bytes are
// the reference's; the runtime's errors still fail the run.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "host/opencl_backend.hpp"
#include "host/runtime_start.hpp"
#include "opencl_support.hpp"
#include "reference/reference_backend.hpp"
#include "tests/support/event_files.hpp"
#include "tests/support/test_data.hpp"
#include "tests/support/tracker_run.hpp"

namespace pltrack {
namespace {

using opencl::FilterKernels;
using opencl::OpenClBackend;
using opencl::OpenClCounters;
using opencl::OpenClOptions;
using opencl::RuntimeStart;
using test::run_stream;

struct StartRun {
  std::string labels, tracks;
  OpenClCounters counters;
  bool on_device = false;
};

StartRun run_with_start(const EventBatch& s, SensorSize sensor, const Params& p, std::shared_ptr<RuntimeStart> start,
                        const OpenClOptions& oo, std::size_t batch, std::size_t push) {
  auto owned = std::make_unique<OpenClBackend>(std::move(start), sensor, p, oo);
  const OpenClBackend& backend = *owned;
  StartRun out;
  std::tie(out.labels, out.tracks) = run_stream(s, sensor, p, std::move(owned), batch, push, [&](const Tracker&) {
    out.counters = backend.counters();
    out.on_device = backend.on_device();
  });
  return out;
}

TEST(OpenClStart, HandOverAtAnyBatchGivesTheReferenceBytes) {
  PLTRACK_REQUIRE_OPENCL(rt);
  test::TempDir tmp;
  const test::LoadedEvents sim =
      test::read_events(test::simulate_file(tmp, "sim.bin", "powerline-flight", 1.0, 2), 1u << 30);
  const EventBatch& s = sim.events;
  const SensorSize sensor = sim.sensor;
  ASSERT_GT(s.size(), 50000u);
  constexpr std::size_t kPush = 4099;  // input batches that cut microbatches
  const std::size_t batches = (s.size() + kPush - 1) / kPush;
  for (const char* preset : {"paper", "robust"}) {
    const Params p = preset_params(preset);
    const auto ref = run_stream(s, sensor, p, std::make_unique<ReferenceBackend>(sensor, p), 4096, kPush);
    ASSERT_GT(std::count(ref.second.begin(), ref.second.end(), '\n'), 0) << "the stream must produce tracks";
    for (const FilterKernels kernels : {FilterKernels::Serial, FilterKernels::Tiles, FilterKernels::Events}) {
      for (const std::size_t from : {std::size_t{1}, std::size_t{3}, batches / 2, batches + 5}) {
        for (const std::size_t match_min : {OpenClOptions::kNeverKernel, std::size_t{0}}) {
          OpenClOptions oo;
          oo.device_from_batch = from;
          oo.wait_for_device = true;
          oo.match_min_events = match_min;
          oo.filter_piece = 1000;
          oo.filter_layout = opencl::FilterLayout{kernels, 16, 256, 1};
          const std::string what = std::string(preset) + ", filter " + std::to_string(static_cast<int>(kernels)) +
                                   ", device from batch " + std::to_string(from) + " of " + std::to_string(batches) +
                                   (match_min == 0 ? ", kernel matching" : ", host matching");
          SCOPED_TRACE(what);
          const StartRun r = run_with_start(s, sensor, p, std::make_shared<RuntimeStart>(rt), oo, 4096, kPush);
          EXPECT_TRUE(r.labels == ref.first) << what << ": labels differ";
          EXPECT_TRUE(r.tracks == ref.second) << what << ": tracks differ";
          const std::size_t on_host = std::min(from, batches);
          EXPECT_EQ(r.counters.host_start_batches, on_host) << what;
          EXPECT_EQ(r.counters.filter_batches, batches - on_host) << what;
          EXPECT_EQ(r.on_device, from < batches) << what;
          if (from < batches && match_min == 0) {
            EXPECT_GT(r.counters.match_launches, 0u) << what;
          }
        }
      }
    }
  }
}

// A runtime that really comes up on its own thread: the hand-over point
// depends on timing, the bytes do not.
TEST(OpenClStart, AsyncStartGivesTheReferenceBytes) {
  PLTRACK_REQUIRE_OPENCL(rt);
  PLTRACK_REQUIRE_DATA("davis346_apriltag.txt");
  const test::LoadedEvents at = test::read_events(test::data_file("davis346_apriltag.txt"), 1u << 30);
  const Params p;
  const auto ref = run_stream(at.events, at.sensor, p, std::make_unique<ReferenceBackend>(at.sensor, p), 4096, 20000);
  for (int round = 0; round < 3; ++round) {
    const StartRun r = run_with_start(at.events, at.sensor, p, std::make_shared<RuntimeStart>(opencl::RuntimeOptions{}),
                                      OpenClOptions{}, 4096, 20000);
    EXPECT_TRUE(r.labels == ref.first) << "round " << round << ": labels differ";
    EXPECT_TRUE(r.tracks == ref.second) << "round " << round << ": tracks differ";
    EXPECT_EQ(r.counters.host_start_batches + r.counters.filter_batches, (at.events.size() + 19999) / 20000);
  }
}

TEST(OpenClStart, TheRuntimesErrorFailsTheRun) {
  PLTRACK_REQUIRE_OPENCL(rt);
  const test::SynthOptions so = test::synth_options(3, 20000);
  const EventBatch s = test::synth_stream(5, so);
  const Params p;
  opencl::RuntimeOptions bad;
  bad.device = 42;
  for (const bool wait : {false, true}) {
    OpenClOptions oo;
    oo.device_from_batch = 2;
    oo.wait_for_device = wait;
    try {
      run_with_start(s, so.sensor, p, std::make_shared<RuntimeStart>(bad), oo, 4096, 1000);
      ADD_FAILURE() << "a device index out of range must fail the run (wait " << wait << ")";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace pltrack
