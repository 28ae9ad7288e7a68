// The per-event distance tests of spec §4 (lines) and §5 (clusters), as pure
// functions of a frozen geometry record. The match kernel is tested against
// exactly these functions, and the host confirms borderline kernel verdicts
// with them, so this arithmetic is the definition of a match.
#pragma once

#include <cmath>

#include "core/events.hpp"
#include "tracker/geometry.hpp"

namespace pltrack {

struct Params;

// What the line-addition test reads of a line: fixed between refit ticks.
struct LineGeom {
  Micros origin = 0;        // the time the centroid's gt_ms is relative to
  double gx = 0, gy = 0;    // centroid
  double gt_ms = 0;
  double mvx = 0, mvy = 0;  // midpoint velocity, px/ms: the fit's for ACTIVE and INITIALIZING, 0 for HIBERNATED
  double ux = 1, uy = 0;    // unit normal in the image plane, n_xy / |n_xy|
  double reach = 0;         // length / 2 + line_reach_px
  bool matchable = false;   // false for a degenerate fit
};

struct Point2 {
  double x = 0, y = 0;
};

// Time in milliseconds relative to an origin (exact division of an integer).
inline double ms_since(Micros t, Micros origin) { return static_cast<double>(t - origin) / 1000.0; }

// m(t): the point of the line at time t closest to the centroid's track.
inline Point2 line_midpoint(const LineGeom& g, Micros t) {
  const double dt = ms_since(t, g.origin) - g.gt_ms;
  return {g.gx + dt * g.mvx, g.gy + dt * g.mvy};
}

struct LineDistances {
  double a = 0;   // |distance to the inferred line|
  double b2 = 0;  // squared distance to the midpoint
};

inline LineDistances line_distances(const LineGeom& g, double ex, double ey, Micros t) {
  const Point2 m = line_midpoint(g, t);
  const double rx = ex - m.x;
  const double ry = ey - m.y;
  const double along_normal = g.ux * rx + g.uy * ry;
  // fabs, not a branch on the sign: an event lies on either side of its
  // line at random, and the mispredicted branch cost more than the test.
  // (The two differ only in the sign of -0 and NaN, which no comparison sees.)
  return {std::fabs(along_normal), rx * rx + ry * ry};
}

// §4: a < line_add_distance and b < length / 2 + reach (compared squared).
// The three conditions are combined with & (all evaluated, no branch): which
// of them fails differs from candidate to candidate in no learnable pattern.
// The distances of a line that is not matchable are computed and ignored.
inline bool line_matches(const LineGeom& g, double ex, double ey, Micros t, double max_distance) {
  const LineDistances d = line_distances(g, ex, ey, t);
  return g.matchable & (d.a < max_distance) & (d.b2 < g.reach * g.reach);
}

// What the cluster-addition test reads of a cluster: its 2-D fit.
struct ClusterGeom {
  double cx = 0, cy = 0;
  double kx = 1, ky = 0;   // unit normal
  double dx = 0, dy = -1;  // unit direction
  double max_center_distance = 0;  // cluster_midpoint_factor * length
  bool valid = false;
};

// §5: |k . (e - c)| < cluster_add_distance and |e - c| < factor * length.
// Without a branch, as line_matches.
inline bool cluster_matches(const ClusterGeom& g, double ex, double ey, double max_distance) {
  const double rx = ex - g.cx;
  const double ry = ey - g.cy;
  const double along_normal = g.kx * rx + g.ky * ry;
  return g.valid & (std::fabs(along_normal) < max_distance) &
         (rx * rx + ry * ry < g.max_center_distance * g.max_center_distance);
}

ClusterGeom make_cluster_geom(const LineFit2& fit, const Params& params);

}  // namespace pltrack
