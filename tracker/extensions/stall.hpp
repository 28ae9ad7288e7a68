// Extension beyond the spec (docs/algorithm.md, "Presets"): lines that stop
// (parameters stall_share, stall_us, stall_min_expected, stall_newest,
// stall_ahead_px).
//
// An event camera sees an edge in proportion to its speed across itself, and
// not at all while it stands. At the turn of a reversal the edge slows to a
// stop within a few ms, but a fit over 50 ms of events (plane or motion
// model) keeps most of the old speed: the line runs on past the turning
// point and off its edge, and when the edge comes back it is outside the
// band. A wide cable's two edges are tracked as two lines a few px apart,
// so the line that ran on lands on the other edge and takes its events (and
// its ID; docs/quality.md, "Hover"). So: a moving line whose events of the
// last stall_us are fewer than stall_share of what its rate over its events
// predicts stands at the offset of its newest events, speed 0, until its
// next refit. Not where those newest events lie ahead of the plane: that is
// a line falling behind an edge that speeds up, not an edge that stops. A
// hibernated line (which stands still, spec §4) stands there too, not at
// the centroid of its 50 ms of events, which lags behind the edge.
#pragma once

#include "core/events.hpp"
#include "tracker/event_set.hpp"
#include "tracker/geometry.hpp"

namespace pltrack {

struct Params;

struct StallRule {
  double share = 0;           // 0: off
  Micros window_us = 3000;    // the recent events: those of this last time
  double min_expected = 30;   // the test needs the rate to predict this many there
  int newest = 20;            // a stopped line stands at the mean offset of this many newest events
  double ahead_px = 0.5;      // not when those lie this far ahead of the plane (falling behind)
  bool on() const { return share > 0; }
  static StallRule from(const Params& p);
};

// Whether the events' rate predicts at least rule.min_expected of them in
// rule.window_us: enough that the newest ones say where the line is.
bool dense_enough(const EventSet& events, const StallRule& rule);

// Whether `fit` moves and its recent events are fewer than the rule's share
// of its rate's, with the newest events not ahead of it.
bool stalled(const PlaneFit& fit, const EventSet& events, Micros now, const StallRule& rule);

// `fit` standing at the mean offset across it of the rule's newest events,
// from `now` on, speed 0; direction and length stay.
PlaneFit stand_at_newest(const PlaneFit& fit, const EventSet& events, Micros now, const StallRule& rule);

}  // namespace pltrack
