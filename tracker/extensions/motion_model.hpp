// Extension beyond the spec (docs/algorithm.md, "Presets"): a motion model
// (parameters motion_rotation, motion_acceleration, motion_min_events,
// motion_min_span_us, motion_max_turn_deg, motion_max_shift_px,
// motion_min_t, motion_reanchor_*)
// for lines that turn or change speed. The spec's plane fit in (x, y, t)
// models a line that translates at a constant speed; a line that rotates
// (a camera roll) or decelerates into a reversal leaves that plane within
// the 50 ms event window, so its far parts stop matching and the line
// breaks into pieces or lags behind. After the plane fit, this model fits
// the events' offsets from the plane's line by least squares in
//   offset = c + v tau + w tau s + a tau^2
// (tau: time from the centroid, s: position along the line from the
// centroid; w: the angle's rate, a: half the acceleration across the line,
// each term only where its parameter is on) and moves the fit to its
// prediction for the middle of the next refit interval: the line's
// position, direction and speed there. The match step reads the moved
// geometry as it reads any fit (LineGeom), so the backends and kernels are
// untouched.
#pragma once

#include "core/events.hpp"
#include "tracker/event_set.hpp"
#include "tracker/geometry.hpp"

namespace pltrack {

struct Params;

struct MotionModel {
  bool rotation = false;       // fit w (the angle's rate)
  bool acceleration = false;   // fit a (acceleration across the line)
  int min_events = 20;         // fewer events: the plane fit stays
  Micros min_span_us = 10000;  // events spanning less time: the plane fit stays
  double max_turn_rad = 0.2;   // a predicted turn larger than this: the plane fit stays
  double max_shift_px = 20;    // a predicted offset from the plane's prediction larger than this: the plane fit stays
  double min_t = 0;            // a term with |estimate| below this many standard errors is left out (0: all kept)
  // A line left behind by a sharp change of speed (a fit over 50 ms
  // follows it late): where the events of the last reanchor_recent_us (at
  // least reanchor_min_events) lie on average more than reanchor_px across
  // from the plane's prediction (after the rotation term), c + v tau is
  // fitted to the events of the last reanchor_fit_us alone (0: off).
  double reanchor_px = 0;
  Micros reanchor_recent_us = 2000;
  Micros reanchor_fit_us = 5000;
  int reanchor_min_events = 30;
  bool on() const { return rotation || acceleration; }
  static MotionModel from(const Params& p);
};

// The fit moved to its prediction at time `at` (on the events' time axis),
// or `fit` itself when the model is off or does not apply (too few events,
// too short a span, an implausible prediction, a degenerate fit).
PlaneFit predict_motion(const PlaneFit& fit, const EventSet& events, Micros at, const MotionModel& model);

}  // namespace pltrack
