// The line merge test of spec §8.3, also used when a promotion meets an
// existing line (§9).
#pragma once

#include <limits>
#include <utility>

#include "tracker/match.hpp"
#include "tracker/objects.hpp"

namespace pltrack {

// A line's geometry at one instant, as the merge test reads it.
struct LineShape {
  Point2 m;       // m(now)
  double dx, dy;  // unit direction
  double ux, uy;  // unit normal
  double length;
  // Extent of the line's events along d, relative to m (lo > hi: none known).
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
};

inline LineShape line_shape(const Line& l, Micros now) {
  return {line_midpoint(l.geom, now), l.fit.dx, l.fit.dy, l.geom.ux, l.geom.uy, l.fit.length};
}

// Fills in the extent of `events` along the shape's direction.
inline void measure_extent(LineShape& s, const EventSet& events) {
  for (const PointEvent& e : events) {
    const double p = s.dx * (e.x - s.m.x) + s.dy * (e.y - s.m.y);
    if (p < s.lo) s.lo = p;
    if (p > s.hi) s.hi = p;
  }
}

struct MergeRule {
  double cos_angle;     // cos(line_merge_angle)
  double max_distance;  // line_merge_distance_px
  double max_gap;       // line_merge_gap_px
};

// Directions within the angle and B's midpoint close to A's inferred line.
inline bool lines_aligned(const LineShape& a, const LineShape& b, const MergeRule& r) {
  if (!directions_within(a.dx, a.dy, b.dx, b.dy, r.cos_angle)) return false;
  const double off = a.ux * (b.m.x - a.m.x) + a.uy * (b.m.y - a.m.y);
  return (off < 0 ? -off : off) < r.max_distance;
}

// The spec's overlap test: midpoints closer than the mean length.
inline bool lines_overlap(const LineShape& a, const LineShape& b) {
  const double rx = b.m.x - a.m.x, ry = b.m.y - a.m.y;
  const double half_sum = (a.length + b.length) / 2.0;
  return rx * rx + ry * ry < half_sum * half_sum;
}

// The project's addition (docs/algorithm.md, decision 10): aligned lines
// whose events, projected on A's direction, leave a gap of at most max_gap
// between them also merge. Without it two collinear pieces of one edge
// never merge: the events between them match both and are dropped (§4), so
// neither can grow across the seam. Needs both extents.
inline bool lines_end_to_end(const LineShape& a, const LineShape& b, const MergeRule& r) {
  if (!(a.lo <= a.hi) || !(b.lo <= b.hi)) return false;
  // B's end points on A's axis.
  const double base = a.dx * (b.m.x - a.m.x) + a.dy * (b.m.y - a.m.y);
  const double c = a.dx * b.dx + a.dy * b.dy;
  double blo = base + c * b.lo, bhi = base + c * b.hi;
  if (blo > bhi) std::swap(blo, bhi);
  const double gap = blo > a.hi ? blo - a.hi : (a.lo > bhi ? a.lo - bhi : 0.0);
  return gap <= r.max_gap;
}

// The whole test, with both extents measured.
inline bool lines_should_merge(const LineShape& a, const LineShape& b, const MergeRule& r) {
  return lines_aligned(a, b, r) && (lines_overlap(a, b) || lines_end_to_end(a, b, r));
}

}  // namespace pltrack
