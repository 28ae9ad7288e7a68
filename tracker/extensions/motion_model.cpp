#include "tracker/extensions/motion_model.hpp"

#include <cmath>

#include <numbers>

#include "tracker/match.hpp"
#include "tracker/params.hpp"

namespace pltrack {
namespace {

// Solves the k x k system A z = b (k <= 4) by Gaussian elimination with
// partial pivoting; false when it is (numerically) singular.
bool solve(double A[4][4], double b[4], int k, double z[4]) {
  for (int c = 0; c < k; ++c) {
    int p = c;
    for (int r = c + 1; r < k; ++r) {
      if (std::fabs(A[r][c]) > std::fabs(A[p][c])) p = r;
    }
    if (!(std::fabs(A[p][c]) > 1e-12 * (std::fabs(A[0][0]) + 1e-300))) return false;
    if (p != c) {
      for (int j = 0; j < k; ++j) std::swap(A[p][j], A[c][j]);
      std::swap(b[p], b[c]);
    }
    for (int r = c + 1; r < k; ++r) {
      const double f = A[r][c] / A[c][c];
      for (int j = c; j < k; ++j) A[r][j] -= f * A[c][j];
      b[r] -= f * b[c];
    }
  }
  for (int c = k - 1; c >= 0; --c) {
    double s = b[c];
    for (int j = c + 1; j < k; ++j) s -= A[c][j] * z[j];
    z[c] = s / A[c][c];
  }
  return true;
}

// solve() on copies (it works in place).
bool solve_copy(const double A[4][4], const double b[4], int k, double z[4]) {
  double a2[4][4], b2[4];
  for (int i = 0; i < 4; ++i) {
    b2[i] = b[i];
    for (int j = 0; j < 4; ++j) a2[i][j] = A[i][j];
  }
  return solve(a2, b2, k, z);
}

// A line left behind by a sharp change of speed (reanchor_px): where the
// recent events lie on average more than reanchor_px across from the
// plane's prediction at their times (after the model's rotation term), the
// model's c + v tau is fitted again to the newest events alone and its
// acceleration dropped. The plane, not the model, is the reference: the
// acceleration term follows a smooth brake, but overshoots a kink.
void reanchor(const EventSet& events, const PlaneFit& fit, double ux, double uy, double w, const MotionModel& model,
              double& c, double& v, double& a) {
  const Micros origin = events.origin();
  const Micros newest = events.newest_t();
  const double v_plane = fit.vx * ux + fit.vy * uy;
  struct Term {
    double off, tau;
  };
  // Offsets after the rotation term, newest first.
  auto term = [&](const PointEvent& e) {
    const double rx = e.x - fit.gx, ry = e.y - fit.gy;
    const double tau = ms_since(e.t, origin) - fit.gt_ms;
    return Term{ux * rx + uy * ry - w * tau * (fit.dx * rx + fit.dy * ry), tau};
  };
  int n = 0;
  double lag = 0;
  const PointEvent* const b = events.begin();
  const PointEvent* q = events.end();
  for (; q > b && q[-1].t > newest - model.reanchor_recent_us; --q) {
    const Term t = term(q[-1]);
    lag += t.off - v_plane * t.tau;
    ++n;
  }
  if (n < model.reanchor_min_events || !(std::fabs(lag / n) > model.reanchor_px)) return;
  double s1 = 0, st = 0, stt = 0, so = 0, sto = 0;
  for (q = events.end(); q > b && q[-1].t > newest - model.reanchor_fit_us; --q) {
    const Term t = term(q[-1]);
    s1 += 1;
    st += t.tau;
    stt += t.tau * t.tau;
    so += t.off;
    sto += t.tau * t.off;
  }
  const double det = s1 * stt - st * st;
  if (!(det > 1e-9 * s1 * s1)) return;
  v = (s1 * sto - st * so) / det;
  c = (so - v * st) / s1;
  a = 0;
}

}  // namespace

MotionModel MotionModel::from(const Params& p) {
  MotionModel m;
  m.rotation = p.motion_rotation;
  m.acceleration = p.motion_acceleration;
  m.min_events = p.motion_min_events;
  m.min_span_us = p.motion_min_span_us;
  m.max_turn_rad = p.motion_max_turn_deg * (std::numbers::pi / 180.0);
  m.max_shift_px = p.motion_max_shift_px;
  m.min_t = p.motion_min_t;
  m.reanchor_px = p.motion_reanchor_px;
  m.reanchor_recent_us = p.motion_reanchor_recent_us;
  m.reanchor_fit_us = p.motion_reanchor_fit_us;
  m.reanchor_min_events = p.motion_reanchor_min_events;
  return m;
}

PlaneFit predict_motion(const PlaneFit& fit, const EventSet& events, Micros at, const MotionModel& model) {
  if (!model.on() || fit.degenerate || static_cast<int>(events.size()) < model.min_events) return fit;
  if (events.end()[-1].t - events.begin()->t < model.min_span_us) return fit;
  const double nxy = std::sqrt(fit.nx * fit.nx + fit.ny * fit.ny);
  const double ux = fit.nx / nxy, uy = fit.ny / nxy;  // the plane's normal in the image
  const double dx = fit.dx, dy = fit.dy;
  const Micros origin = events.origin();
  // Basis of the offset model: 1, tau, then tau s (rotation), tau^2 (acceleration).
  const int k_rot = model.rotation ? 2 : -1;
  const int k_acc = model.acceleration ? (model.rotation ? 3 : 2) : -1;
  const int k = 2 + (model.rotation ? 1 : 0) + (model.acceleration ? 1 : 0);
  double A[4][4] = {}, b[4] = {};
  double bb = 0;  // sum of squared offsets: the residual without solving again
  for (const PointEvent& e : events) {
    const double rx = e.x - fit.gx, ry = e.y - fit.gy;
    const double tau = ms_since(e.t, origin) - fit.gt_ms;
    const double off = ux * rx + uy * ry;
    double f[4] = {1.0, tau, 0.0, 0.0};
    if (k_rot >= 0) f[k_rot] = tau * (dx * rx + dy * ry);
    if (k_acc >= 0) f[k_acc] = tau * tau;
    for (int i = 0; i < k; ++i) {
      for (int j = i; j < k; ++j) A[i][j] += f[i] * f[j];
      b[i] += f[i] * off;
    }
    bb += off * off;
  }
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < i; ++j) A[i][j] = A[j][i];
  }
  double z[4] = {};
  if (!solve_copy(A, b, k, z)) return fit;
  if (model.min_t > 0 && k > 2) {
    // Keep a term only where it is significant: |z_j| >= min_t standard
    // errors (sigma^2 (A^-1)_jj, sigma^2 from the residual); drop the others
    // and solve again without them.
    double rss = bb;
    for (int i = 0; i < k; ++i) rss -= z[i] * b[i];
    const double sigma2 = (rss > 0 ? rss : 0.0) / static_cast<double>(static_cast<int>(events.size()) - k);
    bool keep[4] = {true, true, true, true};
    bool dropped = false;
    for (int j = 2; j < k; ++j) {
      double unit[4] = {0, 0, 0, 0}, col[4] = {};
      unit[j] = 1;
      if (!solve_copy(A, unit, k, col)) return fit;
      const double var = sigma2 * col[j];
      keep[j] = z[j] * z[j] >= model.min_t * model.min_t * (var > 0 ? var : 0.0);
      dropped = dropped || !keep[j];
    }
    if (dropped) {
      int map[4], kk = 0;
      for (int j = 0; j < k; ++j) {
        if (keep[j]) map[kk++] = j;
      }
      double A2[4][4] = {}, b2[4] = {}, z2[4] = {};
      for (int i = 0; i < kk; ++i) {
        b2[i] = b[map[i]];
        for (int j = 0; j < kk; ++j) A2[i][j] = A[map[i]][map[j]];
      }
      if (!solve_copy(A2, b2, kk, z2)) return fit;
      for (int j = 0; j < 4; ++j) z[j] = 0;
      for (int i = 0; i < kk; ++i) z[map[i]] = z2[i];
    }
  }
  const double w = k_rot >= 0 ? z[k_rot] : 0.0;
  double a = k_acc >= 0 ? z[k_acc] : 0.0;
  if (model.reanchor_px > 0) reanchor(events, fit, ux, uy, w, model, z[0], z[1], a);
  const double tp = ms_since(at, origin) - fit.gt_ms;
  const double offset = z[0] + z[1] * tp + a * tp * tp;  // across the plane's line, at the centroid's position along it
  const double plane_offset = (fit.vx * ux + fit.vy * uy) * tp;
  const double turn = w * tp;  // rad, counter-clockwise
  if (!(std::fabs(offset - plane_offset) <= model.max_shift_px) || !(std::fabs(turn) <= model.max_turn_rad)) return fit;
  // The normal turned by `turn` (to first order: u - turn d, normalised).
  double nux = ux - turn * dx, nuy = uy - turn * dy;
  const double norm = std::sqrt(nux * nux + nuy * nuy);
  nux /= norm;
  nuy /= norm;
  const double speed = z[1] + 2.0 * a * tp;  // px/ms across the line at `at`
  PlaneFit out = fit;
  out.gx = fit.gx + offset * nux;
  out.gy = fit.gy + offset * nuy;
  out.gt_ms = fit.gt_ms + tp;
  out.nx = nux * nxy;
  out.ny = nuy * nxy;
  out.dx = nuy;
  out.dy = -nux;
  out.vx = speed * nux;
  out.vy = speed * nuy;
  return out;
}

}  // namespace pltrack
