#include "tracker/extensions/flanks.hpp"

#include <algorithm>
#include <cstring>

#include "tracker/params.hpp"

namespace pltrack {

FlankRule FlankRule::from(const Params& p) {
  FlankRule r;
  r.on = p.centre_correction || p.clutter_max_flank > 0 || p.init_retry_us > 0 || p.hibernated_max_flank > 0;
  r.all_lines = p.clutter_max_flank > 0 || p.init_retry_us > 0;
  r.band = p.line_add_distance_px;
  r.outer = p.line_add_distance_px + p.flank_px;
  return r;
}

namespace {

bool can_count(const FlankRule& rule, const Line& l) { return (l.id >= 0 || rule.all_lines) && l.geom.matchable; }

// The count of `e` beside a line of geometry g, if it lies beside it.
void count_beside(const FlankRule& rule, const LineGeom& g, const Event& e, FlankCounts& flanks) {
  const Point2 m = line_midpoint(g, e.t);
  const double ex = e.x - m.x, ey = e.y - m.y;
  const bool flip = g.uy < 0 || (g.uy == 0 && g.ux < 0);
  const double a = (flip ? -1.0 : 1.0) * (g.ux * ex + g.uy * ey);
  const double abs_a = a < 0 ? -a : a;
  if (!(abs_a >= rule.band && abs_a < rule.outer)) return;
  if (!(ex * ex + ey * ey < g.reach * g.reach)) return;
  const int side = a < 0 ? 0 : 1;
  flanks.n[side] += 1;
  flanks.sum[side] += a;
}

}  // namespace

void note_flank(const FlankRule& rule, const Event& e, std::vector<Line>& lines) {
  for (Line& l : lines) {
    if (can_count(rule, l)) count_beside(rule, l.geom, e, l.ext.flanks);
  }
}

void FlankCounter::sync(const FlankRule& rule, const std::vector<Line>& lines, std::uint64_t epoch, Micros t) {
  if (!built_ || epoch != epoch_ || lines.size() < synced_) {
    nx_.clear(), ny_.clear(), k0_.clear(), k1_.clear(), index_.clear();
    synced_ = 0;
    epoch_ = epoch;
    base_ = t;  // the epoch's first unmatched event: every later one is at or after it
    built_ = true;
  }
  if (synced_ == lines.size()) return;
  const std::size_t real = index_.size();  // drop the padding, append, pad again
  nx_.resize(real), ny_.resize(real), k0_.resize(real), k1_.resize(real);
  for (; synced_ < lines.size(); ++synced_) {
    const Line& l = lines[synced_];
    if (!can_count(rule, l)) continue;
    const LineGeom& g = l.geom;
    // m(base + dt) = g0 + (dt + db) mv with db = ms_since(base, origin) - gt_ms;
    // a = s u . (e - m), s the canonical side's sign.
    const double sgn = g.uy < 0 || (g.uy == 0 && g.ux < 0) ? -1.0 : 1.0;
    const double db = ms_since(base_, g.origin) - g.gt_ms;
    const double speed = g.ux * g.mvx + g.uy * g.mvy;
    nx_.push_back(sgn * g.ux);
    ny_.push_back(sgn * g.uy);
    k0_.push_back(sgn * (g.ux * g.gx + g.uy * g.gy + db * speed));
    k1_.push_back(sgn * speed);
    index_.push_back(synced_);
  }
  // Padding for note's blocks of four: a line no event is near (k0 far
  // beyond any distance), its index never read.
  while (nx_.size() % 4 != 0) {
    nx_.push_back(0), ny_.push_back(0), k0_.push_back(1e300), k1_.push_back(0);
  }
}

void FlankCounter::note(const FlankRule& rule, const Event& e, std::vector<Line>& lines, std::uint64_t epoch) {
  sync(rule, lines, epoch, e.t);
  // The pre-test's distance differs from count_beside's by rounding only
  // (coordinates and times of a few thousand px and ms: about 1e-12 px);
  // a margin of 1e-3 px leaves every borderline line to the exact test.
  constexpr double kMargin = 1e-3;
  const double lo = rule.band - kMargin, hi = rule.outer + kMargin;
  const double x = e.x, y = e.y, dt = ms_since(e.t, base_);
  // Four lines at a time (GCC/Clang vector types: SSE2 or NEON, no
  // extension assumed); the arrays are padded with lines that never pass.
  using V = double __attribute__((vector_size(4 * sizeof(double))));
  using M = long long __attribute__((vector_size(4 * sizeof(long long))));
  const V vx = {x, x, x, x}, vy = {y, y, y, y}, vdt = {dt, dt, dt, dt};
  const V vlo = {lo, lo, lo, lo}, vhi = {hi, hi, hi, hi};
  const std::size_t n = nx_.size();
  for (std::size_t from = 0; from < n; from += 4) {
    V nx, ny, k0, k1;
    std::memcpy(&nx, nx_.data() + from, sizeof nx);
    std::memcpy(&ny, ny_.data() + from, sizeof ny);
    std::memcpy(&k0, k0_.data() + from, sizeof k0);
    std::memcpy(&k1, k1_.data() + from, sizeof k1);
    const V a = nx * vx + ny * vy - k0 - k1 * vdt;
    const V abs_a = a < 0 ? -a : a;
    const M near = (abs_a >= vlo) & (abs_a < vhi);
    if (!(near[0] | near[1] | near[2] | near[3])) continue;
    for (std::size_t i = 0; i < 4; ++i) {
      if (!near[i]) continue;
      Line& l = lines[index_[from + i]];
      count_beside(rule, l.geom, e, l.ext.flanks);
    }
  }
}

}  // namespace pltrack
