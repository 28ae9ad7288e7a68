#include "tracker/objects.hpp"

#include <cmath>

#include "tracker/params.hpp"

namespace pltrack {

const char* state_name(LineState s) {
  switch (s) {
    case LineState::Initializing: return "INITIALIZING";
    case LineState::Hibernated: return "HIBERNATED";
    case LineState::Active: return "ACTIVE";
  }
  return "?";
}

LineGeom make_line_geom(const PlaneFit& fit, LineState state, Micros origin, const Params& params) {
  LineGeom g;
  g.origin = origin;
  g.gx = fit.gx;
  g.gy = fit.gy;
  g.gt_ms = fit.gt_ms;
  g.matchable = !fit.degenerate;
  if (fit.degenerate) return g;
  // A hibernated line stands still at its centroid (spec §4).
  const bool moving = state != LineState::Hibernated;
  g.mvx = moving ? fit.vx : 0.0;
  g.mvy = moving ? fit.vy : 0.0;
  const double nxy = std::sqrt(fit.nx * fit.nx + fit.ny * fit.ny);
  g.ux = fit.nx / nxy;
  g.uy = fit.ny / nxy;
  g.reach = fit.length / 2.0 + params.line_reach_px;
  return g;
}

ClusterGeom make_cluster_geom(const LineFit2& fit, const Params& params) {
  ClusterGeom g;
  g.cx = fit.cx;
  g.cy = fit.cy;
  g.kx = fit.kx;
  g.ky = fit.ky;
  g.dx = fit.dx;
  g.dy = fit.dy;
  g.max_center_distance = params.cluster_midpoint_factor * fit.length;
  g.valid = fit.valid;
  return g;
}

}  // namespace pltrack
