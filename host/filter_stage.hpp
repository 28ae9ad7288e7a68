// The §3 filter on the device (kernels/filter.cl): device-resident surfaces
// of active events, one batch at a time, verdicts read back asynchronously.
#pragma once

#include <cstdint>
#include <vector>

#include "host/device.hpp"
#include "host/runtime.hpp"
#include "core/events.hpp"
#include "tracker/sae_filter.hpp"

namespace pltrack::opencl {

class FilterStage {
 public:
  FilterStage(const Runtime& rt, const cl::CommandQueue& queue, SensorSize sensor, const FilterParams& params);

  // Uploads `events` into `batch` and enqueues the filter and the read of the
  // verdicts into batch.pass_host (non-blocking: wait on batch.pass_ready).
  // The events must stay unchanged until then.
  void enqueue(const EventBatch& events, DeviceBatch& batch, Profiler& prof);

  // The surfaces after every enqueued batch (blocking), plane p at
  // p * width * height, row-major: for tests.
  std::vector<Micros> read_surfaces();

 private:
  void scan(Profiler& prof);

  cl::Context context_;
  cl::CommandQueue queue_;
  SensorSize sensor_;
  FilterParams params_;
  std::uint32_t plane_ = 0;
  std::uint32_t keys_ = 0;
  cl::Buffer sae_, cnt_, off_;
  std::vector<std::uint32_t> level_sizes_;  // sizes of the upper scan levels
  std::vector<cl::Buffer> levels_;
  DeviceBuffer pos_, slot_;
  KernelFn fill_u32_, fill_i64_, histogram_, scan_reduce_, scan_serial_, scan_apply_, scatter_, sort_, verdict_,
      update_;
};

}  // namespace pltrack::opencl
