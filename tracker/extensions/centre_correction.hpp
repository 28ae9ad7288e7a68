// Extension centre_correction (parameters centre_correction,
// centre_min_ratio): wide lines. The line band holds one edge of a line
// wider than about 2 px; the other edge's events match nothing and lie
// beside it (flanks.hpp). A line with an ID whose flank events of the last
// check interval lie on one side only, as many as centre_min_ratio of its
// own events there, holds one edge; the other edge is the mean offset of
// those events, and the line's reported midpoint moves halfway to it
// (smoothed over checks: half the old shift, half the new). With enough
// events of its own and no such side, the shift decays by half. Only the
// track rows' x, y change; tracking itself does not.
#pragma once

#include "tracker/match.hpp"
#include "tracker/objects.hpp"

namespace pltrack {

struct Params;

struct CentreRule {
  bool on = false;
  double min_ratio = 0.3;
  Micros check_interval_us = 20000;
  static CentreRule from(const Params& p);
};

// At a check tick `now`, from the flank counts of the interval ending now
// (before they are reset).
void update_centre_shift(const CentreRule& rule, Line& l, Micros now);

// The midpoint a track row reports for `l`, whose m(now) is `m`.
inline Point2 reported_midpoint(const Line& l, Point2 m) {
  const double shift = l.ext.centre_shift;
  if (shift == 0) return m;
  // Along the canonical normal, as the flanks' sides.
  const double sign = (l.geom.uy < 0 || (l.geom.uy == 0 && l.geom.ux < 0)) ? -1.0 : 1.0;
  m.x += shift * sign * l.geom.ux;
  m.y += shift * sign * l.geom.uy;
  return m;
}

}  // namespace pltrack
