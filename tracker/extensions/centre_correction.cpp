#include "tracker/extensions/centre_correction.hpp"

#include "tracker/params.hpp"

namespace pltrack {

CentreRule CentreRule::from(const Params& p) { return {p.centre_correction, p.centre_min_ratio, p.check_interval_us}; }

void update_centre_shift(const CentreRule& rule, Line& l, Micros now) {
  constexpr double kMinFlank = 10;        // events on the busier side, at least
  constexpr double kMaxOtherSide = 0.25;  // the other side holds at most this share of them
  constexpr double kMinOwn = 20;          // events of its own that make a missing side evidence
  if (!rule.on) return;
  const FlankCounts& f = l.ext.flanks;
  const double own = static_cast<double>(l.events.count_after(now - rule.check_interval_us));
  const int hi = f.n[1] > f.n[0] ? 1 : 0;
  const double n_hi = f.n[hi], n_lo = f.n[1 - hi];
  if (n_hi >= kMinFlank && n_hi >= rule.min_ratio * own && n_lo <= kMaxOtherSide * n_hi) {
    l.ext.centre_shift = 0.5 * l.ext.centre_shift + 0.5 * (0.5 * f.sum[hi] / n_hi);
  } else if (own >= kMinOwn) {
    l.ext.centre_shift *= 0.5;
  }
}

}  // namespace pltrack
