#include "tracker/extensions/scene_motion.hpp"

#include <algorithm>
#include <cmath>

#include "tracker/params.hpp"

namespace pltrack {

SceneMotion::SceneMotion(SensorSize sensor, const Params& p)
    : cx_((sensor.width - 1) / 2.0),
      cy_((sensor.height - 1) / 2.0),
      check_interval_us_(p.check_interval_us),
      min_length_px_(p.line_min_length_px),
      slow_px_s_(p.hibernation_scene_speed_px_s),
      // A hibernated line deleted after max_hibernation_us, then available
      // for handover_scene_age_us.
      keep_us_(p.handover_scene_age_us + p.max_hibernation_us + p.line_deletion_age_us + p.check_interval_us) {}

void SceneMotion::estimate(Micros now, std::vector<Line>& lines) {
  constexpr double kRollScale = 100;  // px: w is solved as w * kRollScale, in px/ms like v
  constexpr double kRidge = 0.5;      // in lines' weight: the pull towards no motion
  double m[3][3] = {}, r[3] = {};
  int n = 0;
  for (Line& l : lines) {
    if (l.id < 0 || l.state != LineState::Active || !l.geom.matchable || l.fit.degenerate) continue;
    if (now - l.last_event_t > check_interval_us_ || l.fit.length < min_length_px_) continue;
    const Point2 p = line_midpoint(l.geom, now);
    // The line's longest fit of the last one to two windows.
    LineExtras& x = l.ext;
    if (!x.snap_cur.valid) {
      x.snap_window_start = now;
    } else if (now - x.snap_window_start >= kSnapWindowUs) {
      x.snap_prev = x.snap_cur;
      x.snap_cur = SceneSnap{};
      x.snap_window_start = now;
    }
    if (!x.snap_cur.valid || l.fit.length >= x.snap_cur.length) x.snap_cur = {p.x, p.y, l.fit.dx, l.fit.dy, l.fit.length, now, true};
    const double a[3] = {l.geom.ux, l.geom.uy, (l.geom.ux * -(p.y - cy_) + l.geom.uy * (p.x - cx_)) / kRollScale};
    const double b = l.geom.ux * l.geom.mvx + l.geom.uy * l.geom.mvy;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m[i][j] += a[i] * a[j];
      r[i] += a[i] * b;
    }
    ++n;
  }
  Estimate sm;
  sm.t = now;
  if (n >= 3) {
    for (int i = 0; i < 3; ++i) m[i][i] += kRidge;
    // Gaussian elimination (the matrix is symmetric positive definite).
    for (int k = 0; k < 3; ++k) {
      for (int i = k + 1; i < 3; ++i) {
        const double f = m[i][k] / m[k][k];
        for (int j = k; j < 3; ++j) m[i][j] -= f * m[k][j];
        r[i] -= f * r[k];
      }
    }
    double x[3];
    for (int i = 2; i >= 0; --i) {
      double v = r[i];
      for (int j = i + 1; j < 3; ++j) v -= m[i][j] * x[j];
      x[i] = v / m[i][i];
    }
    sm.vx = x[0];
    sm.vy = x[1];
    sm.w = x[2] / kRollScale;
    sm.known = true;
  }
  history_.push_back(sm);
  const Micros keep_after = now - keep_us_;
  std::size_t drop = 0;
  while (drop < history_.size() && history_[drop].t < keep_after) ++drop;
  if (drop > 0) history_.erase(history_.begin(), history_.begin() + static_cast<std::ptrdiff_t>(drop));
}

bool SceneMotion::slow_across(const Line& l, Micros now) const {
  if (history_.empty() || !l.geom.matchable) return false;
  const Estimate& sm = history_.back();
  if (!sm.known || now - sm.t > check_interval_us_) return false;
  const Point2 m = line_midpoint(l.geom, now);
  const double across = l.geom.ux * (sm.vx - sm.w * (m.y - cy_)) + l.geom.uy * (sm.vy + sm.w * (m.x - cx_));  // px/ms
  return std::fabs(across) * 1000.0 < slow_px_s_;
}

bool SceneMotion::carry(const SceneSnap& snap, Micros now, Point2& at, double& dx, double& dy) const {
  if (!snap.valid) return false;
  at = {snap.x, snap.y};
  dx = snap.dx;
  dy = snap.dy;
  Micros t = snap.t;
  Micros prev = 0;
  bool first = true;
  for (const Estimate& sm : history_) {
    const Micros from = first ? sm.t - check_interval_us_ : prev;
    if (first && from > t) return false;  // the history does not reach back to the snap
    first = false;
    prev = sm.t;
    const Micros a = std::max(t, from), b = std::min(sm.t, now);
    if (b <= a) continue;
    if (!sm.known) return false;
    const double dt = static_cast<double>(b - a) / 1000.0;
    // A rotation by w dt written with + - * / only (the Cayley form: angle
    // 2 atan(w dt / 2), within (w dt)^3 / 12 of it), so every platform
    // rounds it alike.
    const double h = sm.w * dt / 2, q = 1 + h * h;
    const double c = (1 - h * h) / q, s = 2 * h / q;
    const double rx = at.x - cx_, ry = at.y - cy_;
    at.x = cx_ + c * rx - s * ry + sm.vx * dt;
    at.y = cy_ + s * rx + c * ry + sm.vy * dt;
    const double ndx = c * dx - s * dy, ndy = s * dx + c * dy;
    dx = ndx;
    dy = ndy;
    t = b;
  }
  return t == now;
}

}  // namespace pltrack
