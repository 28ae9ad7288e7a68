// Line fits: the 3-D plane fit of a line's events in (x px, y px, t ms)
// (spec §7) and the 2-D line fit of a cluster's or chain's (x, y) (spec §5).
// Both are functions of exact moment sums, so they are deterministic.
#pragma once

#include "tracker/moments.hpp"

namespace pltrack {

struct PlaneFit {
  double gx = 0, gy = 0, gt_ms = 0;  // centroid; t relative to the moments' origin
  double nx = 0, ny = 0, nt = 1;     // unit plane normal, n_t >= 0 (n_t == 0: n_x >= 0)
  double dx = 1, dy = 0;             // unit line direction in the image, (n_y, -n_x) normalised
  double length = 0;                 // sqrt(12 * d3^T C d3), px
  double vx = 0, vy = 0;             // normal velocity of the line, px/ms
  double lambda_min = 0;             // smallest eigenvalue of the covariance (promotion test)
  bool degenerate = true;            // n_x^2 + n_y^2 below the threshold: no usable line
};

// Needs m.n >= 2 (callers keep the old fit below 3 events).
PlaneFit fit_plane(const Moments& m, double degenerate_normal_xy);

struct LineFit2 {
  double cx = 0, cy = 0;      // centroid
  double kx = 1, ky = 0;      // unit normal (smallest eigenvector), k_x >= 0
  double dx = 0, dy = -1;     // unit direction (k_y, -k_x)
  double length = 0;          // sqrt(12 * lambda_max)
  double lambda_max = 0;
  bool valid = false;         // at least 2 events and lambda_max > 0
};

// Uses only the x, y sums of m.
LineFit2 fit_line2(const Moments& m);

// Undirected angle test between unit directions: true when the angle is
// strictly below the threshold given as its cosine (|a . b| > cos).
inline bool directions_within(double ax, double ay, double bx, double by, double cos_threshold) {
  const double c = ax * bx + ay * by;
  return (c < 0 ? -c : c) > cos_threshold;
}

}  // namespace pltrack
