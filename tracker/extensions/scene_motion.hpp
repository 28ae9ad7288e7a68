// Extension: the scene's common motion, the evidence of three rules
// (handover_scene_motion, hibernation_scene_density, hibernated_max_flank).
// At every check tick, the image motion common to the tracked lines over
// the interval that ends there, as a velocity (vx, vy) and a roll rate w
// about the image centre: each ACTIVE line with an ID and an event within
// the interval gives one equation, its speed across itself =
// u . (v + w J (m - c)) (u its normal, m its midpoint, J the quarter turn),
// solved by least squares with a small pull towards no motion (motion along
// parallel lines is not observable; it stays near zero). Fewer than three
// such lines: unknown.
#pragma once

#include <vector>

#include "core/events.hpp"
#include "tracker/match.hpp"
#include "tracker/objects.hpp"

namespace pltrack {

struct Params;

class SceneMotion {
 public:
  // A line's snaps (LineExtras::snap_cur, snap_prev) cover windows of this length.
  static constexpr Micros kSnapWindowUs = 160000;

  SceneMotion(SensorSize sensor, const Params& p);

  // The estimate for the check interval ending at `now`; also updates the
  // snaps of the lines it reads.
  void estimate(Micros now, std::vector<Line>& lines);
  // Whether the last estimate is known, at most one check old, and moves the
  // line across itself slower than hibernation_scene_speed_px_s.
  bool slow_across(const Line& l, Micros now) const;
  // A snap carried from its time to `now` by the estimated motion: false
  // when the motion is not known over the whole time (too few tracked lines
  // at some check in between: a pause, or before the history).
  bool carry(const SceneSnap& snap, Micros now, Point2& at, double& dx, double& dy) const;

 private:
  struct Estimate {
    Micros t = 0;  // the check tick; the estimate holds for (previous tick, t]
    double vx = 0, vy = 0, w = 0;  // px/ms, rad/ms
    bool known = false;
  };
  double cx_, cy_;  // the image centre
  Micros check_interval_us_;
  double min_length_px_;     // line_min_length_px: shorter lines tell nothing
  double slow_px_s_;         // hibernation_scene_speed_px_s
  Micros keep_us_;           // how far back a lost line's snap may lie
  std::vector<Estimate> history_;  // oldest first
};

}  // namespace pltrack
