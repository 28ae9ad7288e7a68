// Extension bridge_crossings: where another line crosses this one, the
// events there match both lines and are dropped (§4), which leaves a gap
// that would cut the line in two at the trim of an ACTIVE line (§8.2). The
// bins where a crossing line with an ID takes events count as filled,
// between the line's own first and last bin; the run found is then shrunk
// to the bins that hold the line's own events. false: spec.
#pragma once

#include <vector>

#include "tracker/line_scratch.hpp"
#include "tracker/match.hpp"
#include "tracker/objects.hpp"
#include "tracker/runs.hpp"

namespace pltrack {

struct Params;

struct CrossingRule {
  bool on = false;
  double cos_merge_angle = 1;  // nearly parallel lines are merging's business, not crossings
  double band = 1.8;           // line_add_distance_px
  double bin_px = 2;
  static CrossingRule from(const Params& p, double cos_merge_angle);
};

// The longest run of the line's bins (s.bins[0, s.own_bins), projected
// through m = m(now)) with the crossings of `lines` bridged. Reads only what
// the per-line check pass does not write (the other lines' id, fit and
// geometry), so it may run in parallel with the other lines' checks.
BinRun bridged_run(const CrossingRule& rule, const Line& l, const Point2& m, Micros now, int max_empty, LineScratch& s,
                   const std::vector<Line>& lines);

}  // namespace pltrack
