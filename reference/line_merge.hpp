// The line merge test of spec §8.3, also used when a promotion meets an
// existing line (§9).
#pragma once

#include "reference/match.hpp"
#include "reference/objects.hpp"

namespace pltrack {

// A line's geometry at one instant, as the merge test reads it.
struct LineShape {
  Point2 m;          // m(now)
  double dx, dy;     // unit direction
  double ux, uy;     // unit normal
  double length;
};

inline LineShape line_shape(const Line& l, Micros now) {
  return {line_midpoint(l.geom, now), l.fit.dx, l.fit.dy, l.geom.ux, l.geom.uy, l.fit.length};
}

// Merge B into A: directions within the angle, B's midpoint close to A's
// inferred line, and the midpoints closer than the mean length plus an
// allowed gap. (The spec has no gap term; without one, two collinear pieces
// of one edge never merge: each grows until the events between them match
// both and are dropped, which leaves them a few px apart for ever.)
inline bool lines_should_merge(const LineShape& a, const LineShape& b, double cos_angle, double max_distance,
                               double max_gap) {
  if (!directions_within(a.dx, a.dy, b.dx, b.dy, cos_angle)) return false;
  const double rx = b.m.x - a.m.x;
  const double ry = b.m.y - a.m.y;
  const double off = a.ux * rx + a.uy * ry;
  if (!((off < 0 ? -off : off) < max_distance)) return false;
  const double half_sum = (a.length + b.length) / 2.0 + max_gap;
  return rx * rx + ry * ry < half_sum * half_sum;
}

}  // namespace pltrack
