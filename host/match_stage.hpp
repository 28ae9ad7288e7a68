// The §4 / §5 distance tests on the device (kernels/match.cl): a device copy
// of the frozen snapshot (float records and the object grid) and the
// per-event classification.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "host/device.hpp"
#include "host/records.hpp"
#include "host/runtime.hpp"

namespace pltrack::opencl {

// Objects per grid cell, CSR: the items of cell c are items[start[c] ..
// start[c + 1]), ascending object indices.
struct ObjectGrid {
  int width = 0, height = 0;  // in cells
  std::vector<std::uint32_t> line_start, cluster_start;
  std::vector<std::int32_t> line_items, cluster_items;
};

// The grid of objects whose cell ranges are given, in index order.
void build_grid(const std::vector<CellRange>& line_cells, const std::vector<CellRange>& cluster_cells, SensorSize sensor,
                ObjectGrid& grid);

// Which objects a launch tests.
struct MatchRange {
  int l_lo = 0, l_hi = 0, c_lo = 0, c_hi = 0;
  bool use_grid = false;  // only those of the event's grid cell (within the ranges)
};

class MatchStage {
 public:
  MatchStage(const Runtime& rt, const cl::CommandQueue& queue);

  // Makes the device snapshot equal to `lines` / `clusters`, of which the
  // first lines_from / clusters_from records are already there (unless a
  // buffer had to grow: then everything is written again). The writes are
  // asynchronous: the vectors must stay unchanged until the next run().
  void upload(const std::vector<PlObjGeom>& lines, std::size_t lines_from, const std::vector<PlObjGeom>& clusters,
              std::size_t clusters_from, Profiler& prof);
  // Replaces the device grid (asynchronous, as upload()).
  void upload_grid(const ObjectGrid& grid, Profiler& prof);

  // Classifies events [begin, begin + count) of `batch`, or the events listed
  // in *list (ascending batch indices) when list is not null; blocking. The
  // launch waits for the events in `after` (the filter pieces it reads,
  // enqueued on another queue).
  void run(const DeviceBatch& batch, std::size_t begin, std::size_t count, const std::vector<std::uint32_t>* list,
           Micros anchor, const MatchRange& range, std::vector<PlMatchOut>& out, Profiler& prof,
           Stage stage = Stage::Match, const std::vector<cl::Event>* after = nullptr);

  std::size_t records_uploaded() const { return records_uploaded_; }

 private:
  cl::Context context_;
  cl::CommandQueue queue_;
  KernelFn match_;
  DeviceBuffer lines_, clusters_, out_, list_;
  DeviceBuffer line_start_, line_items_, cluster_start_, cluster_items_;
  int grid_width_ = 0;
  std::size_t records_uploaded_ = 0;
};

}  // namespace pltrack::opencl
