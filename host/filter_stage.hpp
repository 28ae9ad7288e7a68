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

// Which kernels compute the verdicts (the same ones: kernels/filter.cl).
enum class FilterKernels {
  Events,  // one work-item per event: per-cell index lists (wide devices: GPUs)
  Tiles,   // one work-item per tile of the sensor, its events in stream order
  Serial,  // one work-item for the whole piece, in stream order: the scalar filter (CPUs); Tiles where a
           // parameter age is 2^30 us or more
};

struct FilterLayout {
  FilterKernels kernels = FilterKernels::Events;
  int tile_px = 32;              // Tiles: tile side, px (a power of two)
  std::uint32_t block = 512;     // Tiles: events per work-item of the count and scatter kernels
  std::size_t tile_local = 64;   // Tiles: work-group size cap (used only as far as 32 work-groups remain)
};

// The layout for a device: Serial on a CPU (one thread of the device at the
// scalar filter's cost, the other cores left to the host), Events elsewhere.
FilterLayout default_filter_layout(const cl::Device& device);

class FilterStage {
 public:
  FilterStage(const Runtime& rt, const cl::CommandQueue& queue, SensorSize sensor, const FilterParams& params,
              const FilterLayout& layout = {});

  // Uploads `events` into `batch` and enqueues the filter, in pieces of at
  // most `piece` events, each followed by the non-blocking read of its
  // verdicts into batch.pass_host (wait on a piece's `read`, or on
  // batch.pass_ready for all). The events must stay unchanged until then.
  // The first piece may be shorter (first_piece, 0: `piece`), so that the
  // host can start on the batch sooner.
  void enqueue(const EventBatch& events, DeviceBatch& batch, Profiler& prof,
               std::size_t piece = static_cast<std::size_t>(-1), std::size_t first_piece = 0);

  // The surfaces after every enqueued batch (blocking), plane p at
  // p * width * height, row-major: for tests. Serial kernels: cells older
  // than 2^30 us before their base (which trails the stream by at most
  // that) read as kNever.
  std::vector<Micros> read_surfaces();

  // Makes the surfaces `sae` (blocking), before the first batch: the
  // device takes over the filter from the host's SaeFilter mid-stream.
  // `latest` is the stream's last event so far (no later event is before
  // it; no cell is after it). Cells more than 2^30 us older than it read
  // as never (every age the filter compares is below that, or the serial
  // kernels are not used).
  void load_surfaces(const Surface& sae, Micros latest);

 private:
  // Exclusive prefix sum of in[0, n) into out (may be in); `levels` holds the upper levels.
  void scan(const cl::Buffer& in, const cl::Buffer& out, std::uint32_t n, std::vector<DeviceBuffer>& levels,
            Profiler& prof);
  void filter_piece(DeviceBatch& b, std::size_t begin, std::size_t end, Profiler& prof);
  void filter_piece_tiles(DeviceBatch& b, std::size_t begin, std::size_t end, Profiler& prof);
  void filter_piece_serial(const EventBatch& events, DeviceBatch& b, std::size_t begin, std::size_t end, Profiler& prof);
  void filter_piece_any(const EventBatch& events, DeviceBatch& b, std::size_t begin, std::size_t end, Profiler& prof);
  std::uint32_t block_for(std::size_t n) const;
  std::size_t piece_end(const EventBatch& events, std::size_t begin, std::size_t size) const;
  void read_piece(DeviceBatch& b, FilterPiece fp, Profiler& prof);

  cl::Context context_;
  cl::CommandQueue queue_;
  SensorSize sensor_;
  FilterParams params_;
  std::uint32_t plane_ = 0;
  std::uint32_t keys_ = 0;
  FilterLayout layout_;
  cl::Buffer sae_, cnt_, off_;
  std::vector<DeviceBuffer> levels_;
  DeviceBuffer pos_, slot_;
  KernelFn fill_u32_, fill_i64_, histogram_, scan_reduce_, scan_serial_, scan_apply_, scatter_, sort_, verdict_,
      update_;
  // Tiles.
  int tw_ = 0, th_ = 0;
  std::uint32_t tiles_ = 0, area_ = 0, per_event_ = 0;  // tiles, cells of a region, most tiles per event
  int ts_log2_ = 0;
  cl::Buffer scratch_;  // per tile: its region, both polarities (the halo cells are used)
  DeviceBuffer counts_, list_;
  KernelFn tile_count_, tile_scatter_, tile_filter_, tile_capture_;
  // Serial: 32-bit surfaces relative to base32_ (kernels/filter.cl).
  KernelFn serial_, rebase_;
  cl::Buffer sae32_;
  Micros base32_ = 0;
  bool based_ = false;
};

}  // namespace pltrack::opencl
