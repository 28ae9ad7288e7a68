#include "tracker/extensions/flanks.hpp"

#include "tracker/params.hpp"

namespace pltrack {

FlankRule FlankRule::from(const Params& p) {
  FlankRule r;
  r.on = p.centre_correction || p.clutter_max_flank > 0 || p.init_retry_us > 0 || p.hibernated_max_flank > 0;
  r.all_lines = p.clutter_max_flank > 0 || p.init_retry_us > 0;
  r.band = p.line_add_distance_px;
  r.outer = p.line_add_distance_px + p.flank_px;
  return r;
}

void note_flank(const FlankRule& rule, const Event& e, std::vector<Line>& lines) {
  for (Line& l : lines) {
    if ((l.id < 0 && !rule.all_lines) || !l.geom.matchable) continue;
    const Point2 m = line_midpoint(l.geom, e.t);
    const double ex = e.x - m.x, ey = e.y - m.y;
    const bool flip = l.geom.uy < 0 || (l.geom.uy == 0 && l.geom.ux < 0);
    const double a = (flip ? -1.0 : 1.0) * (l.geom.ux * ex + l.geom.uy * ey);
    const double abs_a = a < 0 ? -a : a;
    if (!(abs_a >= rule.band && abs_a < rule.outer)) continue;
    if (!(ex * ex + ey * ey < l.geom.reach * l.geom.reach)) continue;
    const int side = a < 0 ? 0 : 1;
    l.ext.flanks.n[side] += 1;
    l.ext.flanks.sum[side] += a;
  }
}

}  // namespace pltrack
