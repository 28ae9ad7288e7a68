#include "tracker/extensions/stall.hpp"

#include <algorithm>
#include <cmath>

#include "tracker/match.hpp"
#include "tracker/params.hpp"

namespace pltrack {
namespace {

// The plane's unit normal in the image and the mean offset of the newest k
// events from its line: from the plane's prediction at their own times when
// `at_their_times`, else from the line through the centroid.
struct Newest {
  double ux = 0, uy = 0;
  double offset = 0;
};

Newest newest_offset(const PlaneFit& fit, const EventSet& events, int newest, bool at_their_times) {
  Newest n;
  const double nxy = std::sqrt(fit.nx * fit.nx + fit.ny * fit.ny);
  n.ux = fit.nx / nxy;
  n.uy = fit.ny / nxy;
  const double v = at_their_times ? fit.vx * n.ux + fit.vy * n.uy : 0.0;
  const std::size_t k = std::min<std::size_t>(events.size(), static_cast<std::size_t>(newest));
  double sum = 0;
  for (const PointEvent* q = events.end() - k; q < events.end(); ++q) {
    sum += n.ux * (q->x - fit.gx) + n.uy * (q->y - fit.gy) - v * (ms_since(q->t, events.origin()) - fit.gt_ms);
  }
  n.offset = sum / static_cast<double>(k);
  return n;
}

// Events the set's rate predicts in the rule's window (0: too short a span to tell).
double expected_events(const EventSet& events, const StallRule& rule) {
  if (events.size() < 2) return 0;
  const Micros span = events.newest_t() - events.begin()->t;
  if (span <= rule.window_us) return 0;
  return static_cast<double>(events.size()) * static_cast<double>(rule.window_us) / static_cast<double>(span);
}

}  // namespace

StallRule StallRule::from(const Params& p) {
  StallRule r;
  r.share = p.stall_share;
  r.window_us = p.stall_us;
  r.min_expected = p.stall_min_expected;
  r.newest = p.stall_newest;
  r.ahead_px = p.stall_ahead_px;
  return r;
}

bool dense_enough(const EventSet& events, const StallRule& rule) {
  return expected_events(events, rule) >= rule.min_expected;
}

bool stalled(const PlaneFit& fit, const EventSet& events, Micros now, const StallRule& rule) {
  if (fit.degenerate || (fit.vx == 0 && fit.vy == 0)) return false;
  const double expected = expected_events(events, rule);
  if (expected < rule.min_expected) return false;
  const double seen = static_cast<double>(events.count_after(now - rule.window_us));
  if (!(seen < rule.share * expected)) return false;
  const Newest n = newest_offset(fit, events, rule.newest, true);
  const double v = fit.vx * n.ux + fit.vy * n.uy;
  const double ahead = v > 0 ? n.offset : -n.offset;
  return !(ahead > rule.ahead_px);
}

PlaneFit stand_at_newest(const PlaneFit& fit, const EventSet& events, Micros now, const StallRule& rule) {
  if (fit.degenerate || events.empty()) return fit;
  const Newest n = newest_offset(fit, events, rule.newest, false);
  PlaneFit out = fit;
  out.gx = fit.gx + n.offset * n.ux;
  out.gy = fit.gy + n.offset * n.uy;
  out.gt_ms = ms_since(now, events.origin());
  out.vx = 0;
  out.vy = 0;
  return out;
}

}  // namespace pltrack
