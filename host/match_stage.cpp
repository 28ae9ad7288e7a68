#include "host/match_stage.hpp"

#include <stdexcept>

namespace pltrack::opencl {
namespace {

// CSR of the objects per cell, in index order (so every cell lists ascending indices).
void fill_csr(const std::vector<CellRange>& cells, int gw, std::size_t n_cells, std::vector<std::uint32_t>& start,
              std::vector<std::int32_t>& items) {
  start.assign(n_cells + 1, 0);
  for (const CellRange& r : cells) {
    for (int cy = r.y0; cy <= r.y1; ++cy) {
      for (int cx = r.x0; cx <= r.x1; ++cx) ++start[static_cast<std::size_t>(cy * gw + cx) + 1];
    }
  }
  for (std::size_t c = 0; c < n_cells; ++c) start[c + 1] += start[c];
  items.assign(start[n_cells], 0);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t j = 0; j < cells.size(); ++j) {
    const CellRange& r = cells[j];
    for (int cy = r.y0; cy <= r.y1; ++cy) {
      for (int cx = r.x0; cx <= r.x1; ++cx) {
        items[fill[static_cast<std::size_t>(cy * gw + cx)]++] = static_cast<std::int32_t>(j);
      }
    }
  }
}

}  // namespace

void build_grid(const std::vector<CellRange>& line_cells, const std::vector<CellRange>& cluster_cells, SensorSize sensor,
                ObjectGrid& grid) {
  grid.width = (sensor.width + PL_GRID_CELL - 1) / PL_GRID_CELL;
  grid.height = (sensor.height + PL_GRID_CELL - 1) / PL_GRID_CELL;
  const std::size_t n_cells = static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height);
  fill_csr(line_cells, grid.width, n_cells, grid.line_start, grid.line_items);
  fill_csr(cluster_cells, grid.width, n_cells, grid.cluster_start, grid.cluster_items);
}

MatchStage::MatchStage(const Runtime& rt, const cl::CommandQueue& queue)
    : context_(rt.context()), queue_(queue), match_(rt.program(), "pl_match", rt.device()) {
  // Every buffer exists from the start: a kernel argument is never null.
  lines_.ensure(context_, sizeof(PlObjGeom));
  clusters_.ensure(context_, sizeof(PlObjGeom));
  list_.ensure(context_, sizeof(cl_uint));
  line_start_.ensure(context_, sizeof(cl_uint));
  line_items_.ensure(context_, sizeof(cl_int));
  cluster_start_.ensure(context_, sizeof(cl_uint));
  cluster_items_.ensure(context_, sizeof(cl_int));
}

void MatchStage::upload(const std::vector<PlObjGeom>& lines, std::size_t lines_from,
                        const std::vector<PlObjGeom>& clusters, std::size_t clusters_from, Profiler& prof) {
  if (lines_.ensure(context_, lines.size() * sizeof(PlObjGeom))) lines_from = 0;
  if (clusters_.ensure(context_, clusters.size() * sizeof(PlObjGeom))) clusters_from = 0;
  if (lines.size() > lines_from) {
    write_async(queue_, lines_.get(), lines, lines_from, lines.size() - lines_from, prof);
    records_uploaded_ += lines.size() - lines_from;
  }
  if (clusters.size() > clusters_from) {
    write_async(queue_, clusters_.get(), clusters, clusters_from, clusters.size() - clusters_from, prof);
    records_uploaded_ += clusters.size() - clusters_from;
  }
}

void MatchStage::upload_grid(const ObjectGrid& g, Profiler& prof) {
  const std::size_t cells = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  if (g.line_start.size() != cells + 1 || g.cluster_start.size() != cells + 1) {
    throw std::logic_error("MatchStage::upload_grid: malformed grid");
  }
  grid_width_ = g.width;
  line_start_.ensure(context_, g.line_start.size() * sizeof(cl_uint));
  cluster_start_.ensure(context_, g.cluster_start.size() * sizeof(cl_uint));
  line_items_.ensure(context_, g.line_items.size() * sizeof(cl_int));
  cluster_items_.ensure(context_, g.cluster_items.size() * sizeof(cl_int));
  write_async(queue_, line_start_.get(), g.line_start, 0, g.line_start.size(), prof);
  write_async(queue_, cluster_start_.get(), g.cluster_start, 0, g.cluster_start.size(), prof);
  write_async(queue_, line_items_.get(), g.line_items, 0, g.line_items.size(), prof);
  write_async(queue_, cluster_items_.get(), g.cluster_items, 0, g.cluster_items.size(), prof);
}

void MatchStage::run(const DeviceBatch& b, std::size_t begin, std::size_t count, const std::vector<std::uint32_t>* list,
                     Micros anchor, const MatchRange& range, std::vector<PlMatchOut>& out, Profiler& prof, Stage stage,
                     const std::vector<cl::Event>* after) {
  if (list) count = list->size();
  out.resize(count);
  if (count == 0) return;
  if (!list && begin + count > b.n) throw std::logic_error("MatchStage::run: events outside the device batch");
  if (range.use_grid && grid_width_ == 0) throw std::logic_error("MatchStage::run: no grid uploaded");
  out_.ensure(context_, count * sizeof(PlMatchOut));
  if (list) {
    list_.ensure(context_, count * sizeof(cl_uint));
    write_async(queue_, list_.get(), *list, 0, count, prof);
  }
  match_.set_args(b.t.get(), b.x.get(), b.y.get(), b.pass.get(), static_cast<cl_uint>(begin), static_cast<cl_uint>(count),
                  list_.get(), static_cast<cl_int>(list ? 1 : 0), static_cast<cl_long>(anchor), lines_.get(),
                  static_cast<cl_int>(range.l_lo), static_cast<cl_int>(range.l_hi), clusters_.get(),
                  static_cast<cl_int>(range.c_lo), static_cast<cl_int>(range.c_hi),
                  static_cast<cl_int>(range.use_grid ? 1 : 0), static_cast<cl_int>(grid_width_), line_start_.get(),
                  line_items_.get(), cluster_start_.get(), cluster_items_.get(), out_.get());
  launch(queue_, match_, count, stage, prof, after);
  cl::Event ev;
  queue_.enqueueReadBuffer(out_.get(), CL_FALSE, 0, count * sizeof(PlMatchOut), out.data(), nullptr, &ev);
  prof.add(Stage::Transfer, ev);
  ev.wait();
}

}  // namespace pltrack::opencl
