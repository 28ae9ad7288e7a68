// Margin derivation: docs/opencl.md, section "Why it cannot diverge". The
// comments name the terms of that derivation.
#include "host/records.hpp"

#include <cmath>
#include <algorithm>
#include <cstdlib>
#include <limits>

namespace pltrack::opencl {
namespace {

constexpr double kU = 0x1p-24;   // float unit roundoff (round to nearest)
constexpr double kUd = 0x1p-53;  // double unit roundoff
constexpr double kSafety = 2.0;  // every static margin term is doubled
constexpr double kTiny = 1e-30;  // covers flush-to-zero of subnormals (< 2^-126 per operation)
constexpr double kRange = 0x1p20;  // float frame limit: coordinates, offsets, travel per window

// The smallest float >= v (v finite, >= 0).
float round_up(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// The exact-model description of one test, in double, before rounding.
struct Model {
  double m0x = 0, m0y = 0;  // midpoint at the anchor, as computed in double
  double e0x = 0, e0y = 0;  // bound on |m0 - exact midpoint at the anchor|
  double vx = 0, vy = 0;    // px per microsecond, as computed in double (exact: mv / 1000)
  double ux = 1, uy = 0;
  double thr_a = 0, thr_b2 = 0;
  double ref_err_a = 0, ref_err_b = 0;  // bounds on the reference's own double rounding
};

bool finite_all(const Model& m) {
  const double v[] = {m.m0x, m.m0y, m.e0x, m.e0y, m.vx, m.vy, m.ux, m.uy, m.thr_a, m.thr_b2, m.ref_err_a, m.ref_err_b};
  for (const double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

PlObjGeom host_only() {
  PlObjGeom r{};
  r.flags = PL_OBJ_TESTABLE | PL_OBJ_HOST;
  return r;
}

PlObjGeom make_record(const Model& m, const RecordWindow& w) {
  const double span = static_cast<double>(w.span_us);
  if (!finite_all(m) || std::fabs(m.m0x) >= kRange || std::fabs(m.m0y) >= kRange || span * std::fabs(m.vx) >= kRange ||
      span * std::fabs(m.vy) >= kRange || m.thr_a >= kRange || m.thr_b2 >= kRange * kRange || w.span_us < 0) {
    return host_only();
  }
  PlObjGeom r{};
  r.flags = PL_OBJ_TESTABLE;
  // Integer offset: the kernel's coordinates are ex - ox (exact) and a
  // midpoint below 0.5 px in magnitude at the anchor.
  const long ox = std::lround(m.m0x), oy = std::lround(m.m0y);
  r.ox = static_cast<pl_i32>(ox);
  r.oy = static_cast<pl_i32>(oy);
  const double p0x = m.m0x - static_cast<double>(ox);  // exact (|p0x| <= 0.5, same ulp grid)
  const double p0y = m.m0y - static_cast<double>(oy);
  r.px = static_cast<float>(p0x);
  r.py = static_cast<float>(p0y);
  r.vx = static_cast<float>(m.vx);
  r.vy = static_cast<float>(m.vy);
  r.ux = static_cast<float>(m.ux);
  r.uy = static_cast<float>(m.uy);
  r.thr_a = static_cast<float>(m.thr_a);
  r.thr_b2 = static_cast<float>(m.thr_b2);

  // E_p: parameter rounding plus the double error of the midpoint.
  const double epx = std::fabs(static_cast<double>(r.px) - p0x) + m.e0x;
  const double epy = std::fabs(static_cast<double>(r.py) - p0y) + m.e0y;
  // E_v: float velocity vs the exact mv / 1000.
  const double evx = std::fabs(static_cast<double>(r.vx) - m.vx) + kUd * std::fabs(m.vx);
  const double evy = std::fabs(static_cast<double>(r.vy) - m.vy) + kUd * std::fabs(m.vy);
  // T = t - anchor in [0, span]; its float conversion is exact below 2^24.
  const double conv = span > 0x1p24 ? kU * span : 0.0;
  const double tmax = span + conv;
  const double fvx = std::fabs(static_cast<double>(r.vx)), fvy = std::fabs(static_cast<double>(r.vy));
  // E_q: |fl(T_f * v_f) - T * v|.
  const double eqx = conv * fvx + span * evx + kU * tmax * fvx;
  const double eqy = conv * fvy + span * evy + kU * tmax * fvy;
  // E_m: the midpoint m = p + q, including the rounding of the addition.
  const double emx = epx + eqx + kU * (std::fabs(static_cast<double>(r.px)) + tmax * fvx * (1 + kU));
  const double emy = epy + eqy + kU * (std::fabs(static_cast<double>(r.py)) + tmax * fvy * (1 + kU));
  // Threshold rounding.
  const double eta = std::fabs(static_cast<double>(r.thr_a) - m.thr_a);
  const double etb = std::fabs(static_cast<double>(r.thr_b2) - m.thr_b2);
  const double ka = 1.02 * (std::fabs(m.ux) * emx + std::fabs(m.uy) * emy) + m.ref_err_a + eta;
  const double kb1 = 2.0 * std::max(emx, emy);
  const double kb0 = 2.0 * (emx * emx + emy * emy) + m.ref_err_b + etb;
  r.ka = round_up(kSafety * ka + kTiny);
  r.kb1 = round_up(kSafety * kb1);
  r.kb0 = round_up(kSafety * kb0 + kTiny);
  if (!std::isfinite(r.ka) || !std::isfinite(r.kb1) || !std::isfinite(r.kb0)) return host_only();
  return r;
}

}  // namespace

PlObjGeom line_record(const LineGeom& g, const RecordWindow& w, double max_distance) {
  if (!g.matchable) return PlObjGeom{};  // flags 0: matches nothing, like line_matches
  Model m;
  const Micros since = w.anchor - g.origin;
  if (std::llabs(since) >= (Micros{1} << 52)) return host_only();
  // The reference's midpoint, at the anchor, with the reference's operations.
  const double dt = ms_since(w.anchor, g.origin) - g.gt_ms;
  m.m0x = g.gx + dt * g.mvx;
  m.m0y = g.gy + dt * g.mvy;
  const double dabs_anchor = std::fabs(static_cast<double>(since)) / 1000.0 + std::fabs(g.gt_ms);
  m.e0x = 6 * kUd * (std::fabs(g.gx) + dabs_anchor * std::fabs(g.mvx));
  m.e0y = 6 * kUd * (std::fabs(g.gy) + dabs_anchor * std::fabs(g.mvy));
  m.vx = g.mvx / 1000.0;
  m.vy = g.mvy / 1000.0;
  m.ux = g.ux;
  m.uy = g.uy;
  m.thr_a = max_distance;
  m.thr_b2 = g.reach * g.reach;  // exactly the reference's threshold
  // The reference's rounding: R = |e| + |g| + |dt| |mv| over the window.
  const double dabs = (std::fabs(static_cast<double>(since)) + static_cast<double>(w.span_us)) / 1000.0 + std::fabs(g.gt_ms);
  const double rx = w.sensor.width + std::fabs(g.gx) + dabs * std::fabs(g.mvx);
  const double ry = w.sensor.height + std::fabs(g.gy) + dabs * std::fabs(g.mvy);
  m.ref_err_a = 8 * kUd * (std::fabs(g.ux) * rx + std::fabs(g.uy) * ry);
  m.ref_err_b = 16 * kUd * (rx * rx + ry * ry);
  return make_record(m, w);
}

PlObjGeom cluster_record(const ClusterGeom& g, bool alive, const RecordWindow& w, double max_distance) {
  if (!alive || !g.valid) return PlObjGeom{};
  Model m;
  m.m0x = g.cx;
  m.m0y = g.cy;
  m.ux = g.kx;
  m.uy = g.ky;
  m.thr_a = max_distance;
  m.thr_b2 = g.max_center_distance * g.max_center_distance;
  const double rx = w.sensor.width + std::fabs(g.cx);
  const double ry = w.sensor.height + std::fabs(g.cy);
  m.ref_err_a = 8 * kUd * (std::fabs(g.kx) * rx + std::fabs(g.ky) * ry);
  m.ref_err_b = 16 * kUd * (rx * rx + ry * ry);
  return make_record(m, w);
}

Box line_box(const LineGeom& g, Micros t0, Micros t1) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kBig = 1e7;  // beyond this the rounding of the midpoint is not negligible: no bound
  if (!g.matchable) return Box{};
  // The midpoint moves linearly: over [t0, t1] it stays between its two
  // ends. Outside the box, |e - m| >= reach (1 + 1e-6) + 1e-3, so b >= reach
  // even after the reference's rounding (relative 1e-15 of values < 1e7).
  const Point2 a = line_midpoint(g, t0), b = line_midpoint(g, t1);
  const double h = g.reach * (1 + 1e-6) + 1e-3;
  if (!(std::fabs(a.x) < kBig && std::fabs(a.y) < kBig && std::fabs(b.x) < kBig && std::fabs(b.y) < kBig && h < kBig)) {
    return Box{-kInf, kInf, -kInf, kInf};
  }
  return Box{std::min(a.x, b.x) - h, std::max(a.x, b.x) + h, std::min(a.y, b.y) - h, std::max(a.y, b.y) + h};
}

Box cluster_box(const ClusterGeom& g, bool alive) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kBig = 1e7;
  if (!alive || !g.valid) return Box{};
  const double h = g.max_center_distance * (1 + 1e-6) + 1e-3;
  if (!(std::fabs(g.cx) < kBig && std::fabs(g.cy) < kBig && h < kBig)) return Box{-kInf, kInf, -kInf, kInf};
  return Box{g.cx - h, g.cx + h, g.cy - h, g.cy + h};
}

CellRange box_cells(const Box& b, SensorSize sensor) {
  CellRange r;
  // Events have integer coordinates in [0, width) x [0, height).
  if (!(b.x1 > 0 && b.y1 > 0 && b.x0 < sensor.width - 1 && b.y0 < sensor.height - 1)) return r;
  const double cell = PL_GRID_CELL;
  const int gw = (sensor.width + PL_GRID_CELL - 1) / PL_GRID_CELL;
  const int gh = (sensor.height + PL_GRID_CELL - 1) / PL_GRID_CELL;
  auto clampi = [](double v, int hi) { return v <= 0 ? 0 : (v >= hi ? hi : static_cast<int>(v)); };
  r.x0 = clampi(std::floor(b.x0 / cell), gw - 1);
  r.x1 = clampi(std::floor(b.x1 / cell), gw - 1);
  r.y0 = clampi(std::floor(b.y0 / cell), gh - 1);
  r.y1 = clampi(std::floor(b.y1 / cell), gh - 1);
  return r;
}

FloatTerms float_terms(const PlObjGeom& g, int ex, int ey, Micros t_rel) {
  FloatTerms f;
  const float tf = static_cast<float>(t_rel);
  const float mx = g.px + tf * g.vx;
  const float my = g.py + tf * g.vy;
  const float rx = static_cast<float>(ex - g.ox) - mx;
  const float ry = static_cast<float>(ey - g.oy) - my;
  f.b2 = rx * rx + ry * ry;
  f.mb = PL_MARGIN_CB * f.b2 + g.kb1 * (std::fabs(rx) + std::fabs(ry)) + g.kb0;
  f.db = f.b2 - g.thr_b2;
  const float tx = g.ux * rx;
  const float ty = g.uy * ry;
  f.a = std::fabs(tx + ty);
  f.ma = PL_MARGIN_CA * (std::fabs(tx) + std::fabs(ty)) + g.ka;
  f.da = f.a - g.thr_a;
  return f;
}

// Same operations, same order as pl_classify in kernels/match.cl.
int classify_host(const PlObjGeom& g, int ex, int ey, Micros t_rel) {
  if ((g.flags & PL_OBJ_TESTABLE) == 0) return PL_NO;
  if ((g.flags & PL_OBJ_HOST) != 0) return PL_BORDER;
  const FloatTerms f = float_terms(g, ex, ey, t_rel);
  if (f.db > f.mb) return PL_NO;
  if (f.da > f.ma) return PL_NO;
  if (-f.da > f.ma && -f.db > f.mb) return PL_YES;
  return PL_BORDER;
}

}  // namespace pltrack::opencl
