#include "sim/flight_plan.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pltrack::sim {

PlannedMoves plan_moves(const MovePlan& p, Rng& rng) {
  if (!(p.range_px > 0) || !(p.speed_px_s > 0) || !(p.duration_s > 0)) {
    throw std::invalid_argument("move plan: range, speed and duration must be > 0");
  }
  const double move_min = std::min(p.move_min_px, p.range_px);
  PlannedMoves out;
  double t = 0;
  double s = rng.uniform(-p.range_px / 2, p.range_px / 2);
  double roll = 0.5 * rng.uniform(-p.roll_rad, p.roll_rad);
  auto next_target = [&]() {
    for (int k = 0; k < 32; ++k) {
      const double q = rng.uniform(-p.range_px, p.range_px);
      if (std::fabs(q - s) >= move_min) return q;
    }
    return s > 0 ? -p.range_px : p.range_px;
  };
  double q = next_target();
  double v = p.speed_px_s * rng.uniform(0.6, 1.0);
  // The first move starts under way at 0.6 of its peak speed.
  out.position.add(0, s, std::copysign(0.6 * v, q - s));
  out.roll.add(0, roll, 0);
  bool first = true;
  while (t < p.duration_s) {
    if (!first) {
      q = next_target();
      v = p.speed_px_s * rng.uniform(0.6, 1.0);
    }
    const double d = 1.5 * std::fabs(q - s) / v * (first ? 0.8 : 1.0);
    first = false;
    t += d;
    s = q;
    roll = rng.uniform(-p.roll_rad, p.roll_rad);
    out.position.add(t, s, 0);
    out.roll.add(t, roll, 0);
    if (rng.uniform() < p.pause_prob) {
      const double len = rng.uniform(p.pause_min_s, p.pause_max_s);
      if (len > 0) {
        out.pauses.push_back({t, t + len});
        t += len;
        out.position.add(t, s, 0);
        out.roll.add(t, roll, 0);
      }
    }
  }
  return out;
}

Curve plan_wander(double duration_s, double range_px, double speed_px_s, Rng& rng) {
  if (!(range_px > 0) || !(speed_px_s > 0)) throw std::invalid_argument("wander: range and speed must be > 0");
  std::vector<double> ts, vs;
  double t = 0;
  ts.push_back(0);
  vs.push_back(rng.uniform(-range_px / 2, range_px / 2));
  while (t < duration_s) {
    t += rng.uniform(0.7, 1.3) * 1.5 * range_px / speed_px_s;
    ts.push_back(t);
    vs.push_back(rng.uniform(-range_px, range_px));
  }
  Curve c;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    double slope = 0;
    if (k > 0 && k + 1 < ts.size()) slope = (vs[k + 1] - vs[k - 1]) / (ts[k + 1] - ts[k - 1]);
    if (k == 0 && ts.size() > 1) slope = (vs[1] - vs[0]) / (ts[1] - ts[0]);  // under way from the start
    c.add(ts[k], vs[k], slope);
  }
  return c;
}

}  // namespace pltrack::sim
