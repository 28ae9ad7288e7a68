#include "reference/match_index.hpp"

#include <algorithm>
#include <cmath>

#include "reference/reference_backend.hpp"
#include "tracker/passed_events.hpp"

namespace pltrack {
namespace {

// Widening of every box, px: the rule functions compare distances computed
// in double, so a box must not be tight to the last bit.
constexpr double kMarginPx = 1.0;

constexpr MatchIndex::Box kNoCell{1, 0, 0, 0};

// Widening of a band, px: the exact test computes u . (e - m) in another
// order, which differs from u . e - u . m by a few ulps of values below 1e5.
constexpr double kBandMarginPx = 1e-3;

}  // namespace

MatchIndex::MatchIndex(SensorSize sensor)
    : sensor_(sensor), cols_((sensor.width + kCellPx - 1) / kCellPx), rows_((sensor.height + kCellPx - 1) / kCellPx) {
  const std::size_t cells = static_cast<std::size_t>(cols_) * rows_;
  for (Layer* l : {&lines_, &clusters_}) {
    l->start.assign(cells + 1, 0);
    l->added.resize(cells);
  }
}

MatchIndex::Box MatchIndex::cell_box(double xlo, double ylo, double xhi, double yhi) const {
  if (!(std::isfinite(xlo) && std::isfinite(ylo) && std::isfinite(xhi) && std::isfinite(yhi))) {
    return {0, 0, cols_ - 1, rows_ - 1};  // nothing known: every cell
  }
  // Clamped in double first so that the conversion to int cannot overflow.
  auto cell = [](double v, int n) {
    const double c = std::floor(v / kCellPx);
    return static_cast<int>(std::clamp(c, -1.0, static_cast<double>(n)));
  };
  Box b{std::max(cell(xlo, cols_), 0), std::max(cell(ylo, rows_), 0), std::min(cell(xhi, cols_), cols_ - 1),
        std::min(cell(yhi, rows_), rows_ - 1)};
  if (b.cy0 > b.cy1) return kNoCell;
  return b;
}

// A line matches only within reach of m(t) (b < reach); m(t) moves linearly
// over the interval, and is monotone in t in floating point too, so the box
// of m(from), m(to) widened by the reach holds every match.
MatchIndex::Box MatchIndex::line_box(const LineGeom& g) const {
  if (!g.matchable) return kNoCell;  // line_matches is false
  const Point2 a = line_midpoint(g, from_), b = line_midpoint(g, to_);
  const double r = std::abs(g.reach) + kMarginPx;
  return cell_box(std::min(a.x, b.x) - r, std::min(a.y, b.y) - r, std::max(a.x, b.x) + r, std::max(a.y, b.y) + r);
}

// |u . (e - m(t))| < max_distance with u . m(t) between its values at from
// and to (it is linear in t): u . e lies within that range widened by
// max_distance. Non-finite geometry never matches; its band rejects or not,
// either way the exact test decides nothing differently.
MatchIndex::Band MatchIndex::line_band(const LineGeom& g, double max_distance) const {
  const Point2 a = line_midpoint(g, from_), b = line_midpoint(g, to_);
  const double sa = g.ux * a.x + g.uy * a.y, sb = g.ux * b.x + g.uy * b.y;
  // The dot products round relative to their terms (huge for a fast line).
  const double terms = std::abs(g.ux * a.x) + std::abs(g.uy * a.y) + std::abs(g.ux * b.x) + std::abs(g.uy * b.y);
  const double w = std::abs(max_distance) + kBandMarginPx + 1e-12 * terms;
  return {g.ux, g.uy, std::min(sa, sb) - w, std::max(sa, sb) + w};
}

// A cluster matches only within max_center_distance of its centre.
MatchIndex::Box MatchIndex::cluster_box(const ClusterGeom& g) const {
  if (!g.valid) return kNoCell;
  const double r = std::abs(g.max_center_distance) + kMarginPx;
  return cell_box(g.cx - r, g.cy - r, g.cx + r, g.cy + r);
}

// |k . (e - c)| < max_distance: k . e within k . c +- max_distance.
MatchIndex::Band MatchIndex::cluster_band(const ClusterGeom& g, double max_distance) const {
  const double s = g.kx * g.cx + g.ky * g.cy;
  const double w = std::abs(max_distance) + kBandMarginPx + 1e-12 * (std::abs(g.kx * g.cx) + std::abs(g.ky * g.cy));
  return {g.kx, g.ky, s - w, s + w};
}

// Whether some pixel of the cell may lie in the band: the range of u . p
// over the cell's pixel rectangle meets [lo, hi] (with the margin again, for
// the corners' rounding; NaN keeps the cell).
bool MatchIndex::band_meets_cell(const Band& b, int cx, int cy) const {
  const double x0 = cx * kCellPx, x1 = x0 + (kCellPx - 1), y0 = cy * kCellPx, y1 = y0 + (kCellPx - 1);
  const double ax = b.ux * x0, bx = b.ux * x1, ay = b.uy * y0, by = b.uy * y1;
  const double lo = std::min(ax, bx) + std::min(ay, by), hi = std::max(ax, bx) + std::max(ay, by);
  return !(hi < b.lo - kBandMarginPx || lo > b.hi + kBandMarginPx);
}

void MatchIndex::cells_of(const Box& box, const Band& band, std::vector<std::uint32_t>& out) const {
  if (box.cx0 > box.cx1) return;
  if (!(std::isfinite(band.ux) && std::isfinite(band.uy)) || std::isnan(band.lo) || std::isnan(band.hi)) {
    for (int cy = box.cy0; cy <= box.cy1; ++cy) {
      for (int cx = box.cx0; cx <= box.cx1; ++cx) {
        if (band_meets_cell(band, cx, cy)) out.push_back(static_cast<std::uint32_t>(cy * cols_ + cx));
      }
    }
    return;
  }
  // A line's box often spans the whole sensor, and testing every cell of it
  // at every tick cost ~5 % of a flight. Within a row of cells, both ends of
  // u . p over a cell, min and max, move one way with cx (the products with
  // the cell's x0 and x1 are monotone in floating point too, and the row's
  // y term is the same for the row). So "hi >= band.lo" and "lo <= band.hi"
  // each switch once along the row, and the cells band_meets_cell keeps are
  // one run, found by bisection: the same cells, in the same order.
  const double lo_limit = band.lo - kBandMarginPx, hi_limit = band.hi + kBandMarginPx;
  for (int cy = box.cy0; cy <= box.cy1; ++cy) {
    const double y0 = cy * kCellPx, y1 = y0 + (kCellPx - 1);
    const double ay = band.uy * y0, by = band.uy * y1;
    const double ylo = std::min(ay, by), yhi = std::max(ay, by);
    auto reaches_lo = [&](int cx) {  // hi >= lo_limit (written as in band_meets_cell: !(hi < lo_limit))
      const double x0 = cx * kCellPx, x1 = x0 + (kCellPx - 1);
      return !(std::max(band.ux * x0, band.ux * x1) + yhi < lo_limit);
    };
    auto within_hi = [&](int cx) {  // lo <= hi_limit
      const double x0 = cx * kCellPx, x1 = x0 + (kCellPx - 1);
      return !(std::min(band.ux * x0, band.ux * x1) + ylo > hi_limit);
    };
    // first_where(f, want): the first cx of the box at which f(cx) == want,
    // for f switching once along the row (cx1 + 1 if never).
    // (The steps select without a branch: which way each goes is random.)
    auto first_where = [&](auto&& f, bool want) {
      int a = box.cx0, b = box.cx1 + 1;
      while (a < b) {
        const int m = a + (b - a) / 2;
        const bool left = f(m) == want;
        b = left ? m : b;
        a = left ? a : m + 1;
      }
      return a;
    };
    int from, to;  // the run [from, to)
    if (band.ux >= 0) {  // both ends rise with cx
      from = first_where(reaches_lo, true);
      to = first_where(within_hi, false);
    } else {  // both ends fall with cx
      from = first_where(within_hi, true);
      to = first_where(reaches_lo, false);
    }
    for (int cx = from; cx < to; ++cx) out.push_back(static_cast<std::uint32_t>(cy * cols_ + cx));
  }
}

void MatchIndex::fill(Layer& layer) {
  const std::size_t cells = layer.added.size();
  std::fill(layer.start.begin(), layer.start.end(), 0);
  for (const std::uint32_t c : layer.cells) ++layer.start[c + 1];
  for (std::size_t c = 0; c < cells; ++c) layer.start[c + 1] += layer.start[c];
  layer.items.resize(layer.start[cells]);
  // Objects in index order, so every cell's list comes out ascending; start
  // is the write cursor and is shifted back afterwards.
  std::size_t k = 0;
  for (std::size_t i = 0; i < layer.cells_end.size(); ++i) {
    for (; k < layer.cells_end[i]; ++k) layer.items[layer.start[layer.cells[k]]++] = static_cast<int>(i);
  }
  for (std::size_t c = cells; c > 0; --c) layer.start[c] = layer.start[c - 1];
  layer.start[0] = 0;
  for (const std::uint32_t c : layer.touched) layer.added[c].clear();
  layer.touched.clear();
}

void MatchIndex::add(Layer& layer, int index, const Box& box, const Band& band) {
  layer.cells.clear();
  cells_of(box, band, layer.cells);
  for (const std::uint32_t c : layer.cells) {
    if (layer.added[c].empty()) layer.touched.push_back(c);
    layer.added[c].push_back(index);
  }
}

void MatchIndex::rebuild(const TrackerCore& core) {
  core_ = &core;
  epoch_ = core.snapshot_epoch();
  built_ = true;
  // Every event until the next tick lies in [from_, to_] (others take the scan).
  to_ = core.next_tick() - 1;
  from_ = core.next_tick() - core.params().refit_interval_us;
  line_geom_.clear();
  line_band_.clear();
  lines_.cells.clear();
  lines_.cells_end.clear();
  const double max_line_distance = core.params().line_add_distance_px;
  for (const Line& l : core.lines()) {
    line_geom_.push_back(l.geom);
    line_band_.push_back(line_band(l.geom, max_line_distance));
    cells_of(line_box(l.geom), line_band_.back(), lines_.cells);
    lines_.cells_end.push_back(static_cast<std::uint32_t>(lines_.cells.size()));
  }
  fill(lines_);
  cluster_geom_.clear();
  clusters_.cells.clear();
  clusters_.cells_end.clear();
  const double max_cluster_distance = core.params().cluster_add_distance_px;
  cluster_band_.clear();
  for (const Cluster& c : core.clusters()) {
    cluster_geom_.push_back(c.geom);
    cluster_band_.push_back(cluster_band(c.geom, max_cluster_distance));
    if (c.alive) cells_of(cluster_box(c.geom), cluster_band_.back(), clusters_.cells);
    clusters_.cells_end.push_back(static_cast<std::uint32_t>(clusters_.cells.size()));
  }
  fill(clusters_);
}

// Objects created since the last look: their geometry is final until the next tick.
void MatchIndex::sync(const TrackerCore& core) {
  const auto& lines = core.lines();
  for (std::size_t i = line_geom_.size(); i < lines.size(); ++i) {
    line_geom_.push_back(lines[i].geom);
    line_band_.push_back(line_band(lines[i].geom, core.params().line_add_distance_px));
    add(lines_, static_cast<int>(i), line_box(lines[i].geom), line_band_.back());
  }
  const auto& clusters = core.clusters();
  for (std::size_t i = cluster_geom_.size(); i < clusters.size(); ++i) {
    cluster_geom_.push_back(clusters[i].geom);
    cluster_band_.push_back(cluster_band(clusters[i].geom, core.params().cluster_add_distance_px));
    if (!clusters[i].alive) continue;
    add(clusters_, static_cast<int>(i), cluster_box(clusters[i].geom), cluster_band_.back());
  }
}

MatchVerdict MatchIndex::match(const TrackerCore& core, const Event& e, std::vector<int>& matches) {
  if (!core.anchored() || !(core.sensor() == sensor_) || !sensor_.contains(e.x, e.y)) {
    return match_event(core, e, matches);
  }
  if (!built_ || core_ != &core || epoch_ != core.snapshot_epoch() || core.lines().size() < line_geom_.size() ||
      core.clusters().size() < cluster_geom_.size()) {
    rebuild(core);
  }
  if (e.t < from_ || e.t > to_) return match_event(core, e, matches);
  // Most events create nothing: only look when something was appended.
  if (core.lines().size() != line_geom_.size() || core.clusters().size() != cluster_geom_.size()) sync(core);
  ++indexed_queries_;
  const std::size_t cell = static_cast<std::size_t>(e.y / kCellPx) * cols_ + e.x / kCellPx;
  const double ex = e.x, ey = e.y;

  // The same walk as match_event over an ascending superset of the matches:
  // the cell's gridded objects, then those appended since the rebuild. The
  // band pre-test runs first over all of them without a branch per object
  // (crowded cells hold dozens, and each outcome is unpredictable: the
  // mispredictions cost more than the tests), and the rule functions decide
  // the few that pass, in the same ascending order.
  //
  // in_band(layer, bands) leaves in candidates_ [0, n) the objects of the
  // cell whose band holds u . e (false for NaN, as the test it replaces)
  // and returns n; candidates_ only grows, so it is never zeroed.
  auto in_band = [&](const Layer& layer, const std::vector<Band>& bands) {
    const std::vector<int>& added = layer.added[cell];
    const std::size_t gridded = layer.start[cell + 1] - layer.start[cell];
    if (candidates_.size() < gridded + added.size()) candidates_.resize(gridded + added.size());
    int* out = candidates_.data();
    std::size_t n = 0;
    auto test = [&](const int i) {
      const Band& b = bands[static_cast<std::size_t>(i)];
      const double s = b.ux * ex + b.uy * ey;
      out[n] = i;
      n += (s >= b.lo) & (s <= b.hi);
    };
    const int* items = layer.items.data() + layer.start[cell];
    for (std::size_t k = 0; k < gridded; ++k) test(items[k]);
    for (const int i : added) test(i);
    return n;
  };
  // The candidates' outcomes are counted without a branch on each (in a
  // crowded cell they follow no pattern); the walk stops at two matches.
  MatchVerdict v;
  const double max_line_distance = core.params().line_add_distance_px;
  const std::size_t n_lines = in_band(lines_, line_band_);
  int count = 0, first = -1;
  for (std::size_t k = 0; k < n_lines && count < 2; ++k) {
    const int i = candidates_[k];
    const bool hit = line_matches(line_geom_[static_cast<std::size_t>(i)], ex, ey, e.t, max_line_distance);
    first = (count == 0 && hit) ? i : first;
    count += hit;
  }
  v.line_matches = count;
  v.line = first;
  if (count >= 1) return v;

  const double max_cluster_distance = core.params().cluster_add_distance_px;
  const auto& clusters = core.clusters();
  const std::size_t n_clusters = in_band(clusters_, cluster_band_);
  // The geometry (compact) and liveness: both must hold.
  matches.resize(n_clusters);
  std::size_t found = 0;
  for (std::size_t k = 0; k < n_clusters; ++k) {
    const int i = candidates_[k];
    const auto u = static_cast<std::size_t>(i);
    matches[found] = i;
    found += cluster_matches(cluster_geom_[u], ex, ey, max_cluster_distance) & clusters[u].alive;
  }
  matches.resize(found);
  v.clusters = matches.data();
  v.n_clusters = static_cast<int>(found);
  return v;
}

void MatchIndex::commit(const EventBatch& events, std::size_t begin, std::size_t end, const std::uint8_t* pass,
                        TrackerCore& core, std::vector<int>& matches) {
  for_each_passed(pass, begin, end, core, passed_, [&](std::size_t i) {
    const Event e = events[i];
    core.commit_filtered(e, match(core, e, matches));
  });
}

}  // namespace pltrack
