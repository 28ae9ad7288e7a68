// Lines built from their geometry alone (no events), for the extensions'
// rules that read only a line's fit, geometry, state and ID.
#pragma once

#include <cmath>

#include "tracker/objects.hpp"
#include "tracker/params.hpp"

namespace pltrack::test {

// A line through (x, y) at time 0 along the direction angle theta (rad),
// `length` px long, moving across itself (along its normal) at `v` px/ms.
inline Line made_line(double x, double y, double theta, double length, double v, LineState state = LineState::Active,
                      std::int64_t id = 0, const Params& p = Params{}) {
  Line l;
  l.id = id;
  l.state = state;
  PlaneFit& f = l.fit;
  f.gx = x;
  f.gy = y;
  f.gt_ms = 0;
  f.dx = std::cos(theta);
  f.dy = std::sin(theta);
  // n = (n_xy, n_t) with d = (n_y, -n_x) and the speed -n_t / |n_xy| = v.
  const double ux = -f.dy, uy = f.dx, s = 1.0 / std::sqrt(1.0 + v * v);
  f.nx = ux * s;
  f.ny = uy * s;
  f.nt = -v * s;
  f.vx = v * ux;
  f.vy = v * uy;
  f.length = length;
  f.degenerate = false;
  l.geom = make_line_geom(f, state, 0, p);
  return l;
}

}  // namespace pltrack::test
