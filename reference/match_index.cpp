#include "reference/match_index.hpp"

#include <algorithm>
#include <cmath>

#include "reference/reference_backend.hpp"

namespace pltrack {
namespace {

// Widening of every box, px: the rule functions compare distances computed
// in double, so a box must not be tight to the last bit.
constexpr double kMarginPx = 1.0;

}  // namespace

MatchIndex::MatchIndex(SensorSize sensor, std::size_t min_objects)
    : sensor_(sensor), min_objects_(min_objects), cols_((sensor.width + kCellPx - 1) / kCellPx), rows_((sensor.height + kCellPx - 1) / kCellPx) {}

MatchIndex::Box MatchIndex::cell_box(double xlo, double ylo, double xhi, double yhi) const {
  if (!(std::isfinite(xlo) && std::isfinite(ylo) && std::isfinite(xhi) && std::isfinite(yhi))) {
    return {0, 0, cols_ - 1, rows_ - 1};  // nothing known: every cell
  }
  // Clamped in double first so that the conversion to int cannot overflow.
  auto cell = [](double v, int n) {
    const double c = std::floor(v / kCellPx);
    return static_cast<int>(std::clamp(c, -1.0, static_cast<double>(n)));
  };
  Box b{cell(xlo, cols_), cell(ylo, rows_), cell(xhi, cols_), cell(yhi, rows_)};
  b.cx0 = std::max(b.cx0, 0);
  b.cy0 = std::max(b.cy0, 0);
  b.cx1 = std::min(b.cx1, cols_ - 1);
  b.cy1 = std::min(b.cy1, rows_ - 1);
  if (b.cy0 > b.cy1) b.cx0 = b.cx1 + 1;  // empty either way
  return b;
}

void MatchIndex::fill(CellLists& lists, const std::vector<Box>& boxes) {
  const std::size_t cells = static_cast<std::size_t>(cols_) * rows_;
  lists.start.assign(cells + 1, 0);
  for (const Box& b : boxes) {
    for (int cy = b.cy0; b.cx0 <= b.cx1 && cy <= b.cy1; ++cy) {
      for (int cx = b.cx0; cx <= b.cx1; ++cx) ++lists.start[static_cast<std::size_t>(cy) * cols_ + cx + 1];
    }
  }
  for (std::size_t c = 0; c < cells; ++c) lists.start[c + 1] += lists.start[c];
  lists.items.resize(lists.start[cells]);
  // Objects in index order, so every cell's list comes out ascending; start
  // is used as the write cursor and shifted back afterwards.
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    for (int cy = b.cy0; b.cx0 <= b.cx1 && cy <= b.cy1; ++cy) {
      for (int cx = b.cx0; cx <= b.cx1; ++cx) {
        lists.items[lists.start[static_cast<std::size_t>(cy) * cols_ + cx]++] = static_cast<int>(i);
      }
    }
  }
  for (std::size_t c = cells; c > 0; --c) lists.start[c] = lists.start[c - 1];
  lists.start[0] = 0;
}

void MatchIndex::rebuild(const TrackerCore& core) {
  core_ = &core;
  epoch_ = core.snapshot_epoch();
  built_ = true;
  const auto& lines = core.lines();
  const auto& clusters = core.clusters();
  lines_indexed_ = lines.size();
  clusters_indexed_ = clusters.size();
  use_grid_ = core.anchored() && lines.size() + clusters.size() >= min_objects_;
  if (!use_grid_) return;
  // Every event until the next tick lies in [from_, to_] (others take the scan).
  to_ = core.next_tick() - 1;
  from_ = core.next_tick() - core.params().refit_interval_us;

  // A line matches only within reach of m(t) (b < reach); m(t) moves
  // linearly over the interval (and is monotone in t in floating point too),
  // so the box of m(from), m(to) widened by the reach holds every match.
  boxes_.clear();
  for (const Line& l : lines) {
    if (!l.geom.matchable) {
      boxes_.push_back({1, 0, 0, 0});  // line_matches is false: in no cell
      continue;
    }
    const Point2 a = line_midpoint(l.geom, from_), b = line_midpoint(l.geom, to_);
    const double r = std::abs(l.geom.reach) + kMarginPx;
    boxes_.push_back(cell_box(std::min(a.x, b.x) - r, std::min(a.y, b.y) - r, std::max(a.x, b.x) + r,
                              std::max(a.y, b.y) + r));
  }
  fill(lines_, boxes_);

  // A cluster matches only within max_center_distance of its centre.
  boxes_.clear();
  for (const Cluster& c : clusters) {
    if (!c.alive || !c.geom.valid) {
      boxes_.push_back({1, 0, 0, 0});
      continue;
    }
    const double r = std::abs(c.geom.max_center_distance) + kMarginPx;
    boxes_.push_back(cell_box(c.geom.cx - r, c.geom.cy - r, c.geom.cx + r, c.geom.cy + r));
  }
  fill(clusters_, boxes_);
}

MatchVerdict MatchIndex::match(const TrackerCore& core, const Event& e, std::vector<int>& matches) {
  const auto& lines = core.lines();
  const auto& clusters = core.clusters();
  if (!built_ || core_ != &core || epoch_ != core.snapshot_epoch() || lines.size() < lines_indexed_ ||
      clusters.size() < clusters_indexed_) {
    rebuild(core);
  }
  if (!use_grid_ || e.t < from_ || e.t > to_ || !sensor_.contains(e.x, e.y) || !(core.sensor() == sensor_)) {
    return match_event(core, e, matches);
  }
  ++indexed_queries_;
  const std::size_t cell = static_cast<std::size_t>(e.y / kCellPx) * cols_ + e.x / kCellPx;
  const double ex = e.x, ey = e.y;

  // The same walk as match_event over an ascending superset of the matches:
  // the cell's indexed objects, then those created since the rebuild.
  MatchVerdict v;
  const double max_line_distance = core.params().line_add_distance_px;
  auto line = [&](int i) {
    if (!line_matches(lines[static_cast<std::size_t>(i)].geom, ex, ey, e.t, max_line_distance)) return false;
    if (++v.line_matches == 1) v.line = i;
    return v.line_matches == 2;
  };
  for (std::uint32_t k = lines_.start[cell]; k < lines_.start[cell + 1]; ++k) {
    if (line(lines_.items[k])) return v;
  }
  for (std::size_t i = lines_indexed_; i < lines.size(); ++i) {
    if (line(static_cast<int>(i))) return v;
  }
  if (v.line_matches == 1) return v;

  matches.clear();
  const double max_cluster_distance = core.params().cluster_add_distance_px;
  auto cluster = [&](int i) {
    const Cluster& c = clusters[static_cast<std::size_t>(i)];
    if (c.alive && cluster_matches(c.geom, ex, ey, max_cluster_distance)) matches.push_back(i);
  };
  for (std::uint32_t k = clusters_.start[cell]; k < clusters_.start[cell + 1]; ++k) cluster(clusters_.items[k]);
  for (std::size_t i = clusters_indexed_; i < clusters.size(); ++i) cluster(static_cast<int>(i));
  v.clusters = matches.data();
  v.n_clusters = static_cast<int>(matches.size());
  return v;
}

}  // namespace pltrack
