#include "tbb/match_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pltrack {
namespace {

// Beyond this magnitude the grid gives no bound (the object goes into every
// cell); below it the double rounding of the tests is under 1e-8 px, far
// inside the margins.
constexpr double kBig = 1e7;
double widen(double v) { return v * (1 + 1e-6) + 1e-3; }

}  // namespace

MatchGrid::MatchGrid(SensorSize sensor, const Params& params, int cell_px)
    : sensor_(sensor), line_distance_(params.line_add_distance_px), cluster_distance_(params.cluster_add_distance_px),
      cell_px_(std::max(1, cell_px)) {
  grid_w_ = (sensor.width + cell_px_ - 1) / cell_px_;
  grid_h_ = (sensor.height + cell_px_ - 1) / cell_px_;
  for (int x = 0; x < sensor.width; ++x) column_of_x_.push_back(static_cast<std::uint32_t>(x / cell_px_));
  for (int y = 0; y < sensor.height; ++y) row_of_y_.push_back(static_cast<std::uint32_t>((y / cell_px_) * grid_w_));
}

MatchGrid::Region MatchGrid::line_region(const LineGeom& g) const {
  // m(t) moves linearly, so over [t0, t1] it stays on the segment between
  // its two ends: b < reach keeps e within reach of that segment's box, and
  // a < distance keeps u . e within distance of u . m.
  const Point2 a = line_midpoint(g, t0_), b = line_midpoint(g, t1_);
  const double h = widen(g.reach), d = widen(line_distance_);
  const double sa = g.ux * a.x + g.uy * a.y, sb = g.ux * b.x + g.uy * b.y;
  Region r{std::min(a.x, b.x) - h, std::max(a.x, b.x) + h, std::min(a.y, b.y) - h, std::max(a.y, b.y) + h,
           g.ux, g.uy, std::min(sa, sb) - d, std::max(sa, sb) + d, false};
  for (const double v : {a.x, a.y, b.x, b.y, h, sa, sb}) {
    if (!(std::fabs(v) < kBig)) r.everywhere = true;
  }
  return r;
}

MatchGrid::Region MatchGrid::cluster_region(const ClusterGeom& g) const {
  const double h = widen(g.max_center_distance), d = widen(cluster_distance_);
  const double s = g.kx * g.cx + g.ky * g.cy;
  Region r{g.cx - h, g.cx + h, g.cy - h, g.cy + h, g.kx, g.ky, s - d, s + d, false};
  for (const double v : {g.cx, g.cy, h, s}) {
    if (!(std::fabs(v) < kBig)) r.everywhere = true;
  }
  return r;
}

void MatchGrid::cover(const Region& r, std::int32_t object, std::vector<Hit>& out) const {
  const std::uint32_t ncells = static_cast<std::uint32_t>(grid_w_ * grid_h_);
  if (r.everywhere) {
    for (std::uint32_t c = 0; c < ncells; ++c) out.push_back({c, object});
    return;
  }
  // Events have integer coordinates in [0, width) x [0, height).
  const double bx0 = std::max(r.x0, 0.0), bx1 = std::min(r.x1, sensor_.width - 1.0);
  const double by0 = std::max(r.y0, 0.0), by1 = std::min(r.y1, sensor_.height - 1.0);
  if (!(bx0 <= bx1 && by0 <= by1)) return;
  const double s = cell_px_;
  // Cells by table and the slab's bounds by one reciprocal: the divisions
  // per row of cells were most of a build (which the tracking thread waits
  // for at every tick). The reciprocal's rounding (an ulp) is far inside
  // the one-px widening below.
  const int cy0 = static_cast<int>(row_of_y_[static_cast<std::size_t>(by0)] / static_cast<std::uint32_t>(grid_w_));
  const int cy1 = static_cast<int>(row_of_y_[static_cast<std::size_t>(by1)] / static_cast<std::uint32_t>(grid_w_));
  const bool slab = std::fabs(r.ux) > 1e-6;
  const double inv_ux = slab ? 1.0 / r.ux : 0.0;
  for (int cy = cy0; cy <= cy1; ++cy) {
    // The slab's x range over this row of cells, one px wider for rounding.
    double xa = bx0, xb = bx1;
    if (slab) {
      const double ya = r.uy * std::max(by0, cy * s), yb = r.uy * std::min(by1, cy * s + s - 1);
      double p = (r.lo - std::max(ya, yb)) * inv_ux, q = (r.hi - std::min(ya, yb)) * inv_ux;
      if (p > q) std::swap(p, q);
      xa = std::max(xa, p - 1.0);
      xb = std::min(xb, q + 1.0);
    }
    if (!(xa <= xb)) continue;
    // bx0 <= xa <= xb <= bx1: columns of the sensor.
    const std::uint32_t row = static_cast<std::uint32_t>(cy * grid_w_);
    const std::uint32_t cx0 = column_of_x_[static_cast<std::size_t>(xa)], cx1 = column_of_x_[static_cast<std::size_t>(xb)];
    for (std::uint32_t cx = cx0; cx <= cx1; ++cx) out.push_back({row + cx, object});
  }
}

void MatchGrid::index(std::vector<Hit>& hits, Cells& cells) const {
  // A counting sort by cell, stable: objects stay in ascending order in each cell.
  const std::size_t ncells = static_cast<std::size_t>(grid_w_) * grid_h_;
  cells.begin.assign(ncells + 1, 0);
  for (const Hit& h : hits) ++cells.begin[h.cell + 1];
  for (std::size_t c = 0; c < ncells; ++c) cells.begin[c + 1] += cells.begin[c];
  cells.items.resize(hits.size());
  std::vector<std::uint32_t>& at = cells.begin;  // advanced while filling, restored below
  for (const Hit& h : hits) cells.items[at[h.cell]++] = h.object;
  for (std::size_t c = ncells; c > 0; --c) at[c] = at[c - 1];
  at[0] = 0;
}

void MatchGrid::build(const TrackerCore& core, Micros t0, Micros t1) {
  t0_ = t0;
  t1_ = t1;
  const auto& lines = core.lines();
  lines_.clear();
  bands_.clear();
  hits_.clear();
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < lines.size(); ++j) {
    lines_.push_back(lines[j].geom);
    Band band{0, 0, -inf, inf};
    if (lines[j].geom.matchable) {
      const Region r = line_region(lines[j].geom);
      // The slab holds every match by the margins of line_region (the same
      // argument as for the cells), so the pre-test changes no verdict.
      if (!r.everywhere) band = {r.ux, r.uy, r.lo, r.hi};
      cover(r, static_cast<std::int32_t>(j), hits_);
    }
    bands_.push_back(band);
  }
  index(hits_, line_cells_);
  const auto& clusters = core.clusters();
  clusters_.clear();
  hits_.clear();
  for (std::size_t j = 0; j < clusters.size(); ++j) {
    clusters_.push_back(clusters[j].geom);
    if (clusters[j].alive && clusters[j].geom.valid) {
      cover(cluster_region(clusters[j].geom), static_cast<std::int32_t>(j), hits_);
    }
  }
  index(hits_, cluster_cells_);
}

template <class Sink>
void MatchGrid::for_matching_clusters(const Event& e, std::size_t cell, Sink&& sink) const {
  const double ex = e.x, ey = e.y;
  // The tests of a group of the cell's clusters without a branch per
  // cluster (their outcomes follow no pattern), then the hits in order.
  constexpr std::uint32_t kGroup = 32;
  std::int32_t hits[kGroup];
  const std::uint32_t begin = cluster_cells_.begin[cell], end = cluster_cells_.begin[cell + 1];
  for (std::uint32_t from = begin; from < end; from += kGroup) {
    const std::uint32_t to = std::min(end, from + kGroup);
    int n = 0;
    for (std::uint32_t k = from; k < to; ++k) {
      const std::int32_t j = cluster_cells_.items[k];
      hits[n] = j;
      n += cluster_matches(clusters_[static_cast<std::size_t>(j)], ex, ey, cluster_distance_);
    }
    for (int q = 0; q < n; ++q) sink(hits[q]);
  }
}

void MatchGrid::match(const Event& e, SnapVerdict& v) const {
  v.line = -1;
  v.line_matches = 0;
  v.n_clusters = 0;
  const double ex = e.x, ey = e.y;
  const std::size_t cell = cell_of(e);
  // As MatchIndex::match: the band pre-test over a group of the cell's lines
  // without a branch per line (crowded cells hold dozens, and the outcomes
  // follow no pattern), then the rule function on those that pass, counted
  // without a branch either; the walk stops at two matches.
  constexpr std::uint32_t kGroup = 32;
  std::int32_t passed[kGroup];
  const std::uint32_t begin = line_cells_.begin[cell], end = line_cells_.begin[cell + 1];
  int count = 0, first = -1;
  for (std::uint32_t from = begin; from < end && count < 2; from += kGroup) {
    const std::uint32_t to = std::min(end, from + kGroup);
    int n = 0;
    for (std::uint32_t k = from; k < to; ++k) {
      const std::int32_t j = line_cells_.items[k];
      const Band& b = bands_[static_cast<std::size_t>(j)];
      const double s = b.ux * ex + b.uy * ey;
      passed[n] = j;
      n += (s >= b.lo) & (s <= b.hi);  // false for NaN, as the test it stands for
    }
    for (int q = 0; q < n && count < 2; ++q) {
      const std::int32_t j = passed[q];
      const bool hit = line_matches(lines_[static_cast<std::size_t>(j)], ex, ey, e.t, line_distance_);
      first = (count == 0 && hit) ? j : first;
      count += hit;
    }
  }
  v.line_matches = static_cast<std::int16_t>(count);
  v.line = first;
  if (count >= 1) return;
  for_matching_clusters(e, cell, [&](int j) {
    if (v.n_clusters < SnapVerdict::kInline) v.clusters[v.n_clusters] = j;
    if (v.n_clusters <= SnapVerdict::kInline) ++v.n_clusters;  // kInline + 1: "more", see matching_clusters
  });
}

void MatchGrid::line_cells(const LineGeom& g, std::vector<std::uint32_t>& out) const {
  if (!g.matchable) return;
  std::vector<Hit> hits;
  cover(line_region(g), 0, hits);
  for (const Hit& h : hits) out.push_back(h.cell);
}

void MatchGrid::cluster_cells(const ClusterGeom& g, std::vector<std::uint32_t>& out) const {
  if (!g.valid) return;
  std::vector<Hit> hits;
  cover(cluster_region(g), 0, hits);
  for (const Hit& h : hits) out.push_back(h.cell);
}

void MatchGrid::matching_clusters(const Event& e, std::vector<int>& out) const {
  out.clear();
  for_matching_clusters(e, cell_of(e), [&](int j) { out.push_back(j); });
}

}  // namespace pltrack
