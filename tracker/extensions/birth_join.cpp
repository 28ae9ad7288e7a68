#include "tracker/extensions/birth_join.hpp"

#include <cmath>

#include "tracker/params.hpp"

namespace pltrack {

Line* birth_join_target(const Line& fresh, const LineShape& b, std::vector<Line>& lines, Micros t, const MergeRule& merge,
                        const Params& p) {
  if (!(p.birth_join_distance_px > 0)) return nullptr;
  const MergeRule band{merge.cos_angle, p.birth_join_distance_px, merge.max_gap};
  for (Line& a : lines) {
    if (a.fit.degenerate || a.state == LineState::Initializing) continue;
    const LineShape sa = line_shape(a, t);
    if (!lines_aligned(sa, b, band) || !lines_overlap(sa, b)) continue;
    const double dv = (fresh.geom.mvx - a.geom.mvx) * sa.ux + (fresh.geom.mvy - a.geom.mvy) * sa.uy;  // px/ms
    if (std::fabs(dv) * 1000.0 < p.birth_join_min_dv_px_s) continue;
    return &a;
  }
  return nullptr;
}

}  // namespace pltrack
