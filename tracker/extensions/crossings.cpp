#include "tracker/extensions/crossings.hpp"

#include <algorithm>

#include "tracker/params.hpp"

namespace pltrack {

CrossingRule CrossingRule::from(const Params& p, double cos_merge_angle) {
  return {p.bridge_crossings, cos_merge_angle, p.line_add_distance_px, p.bin_px};
}

BinRun bridged_run(const CrossingRule& rule, const Line& l, const Point2& m, Micros now, int max_empty, LineScratch& s,
                   const std::vector<Line>& lines) {
  std::vector<std::int64_t>& bins = s.bins;
  const std::size_t own = bins.size();
  if (own == 0) return longest_run_of_bins(bins, max_empty, s.runs);
  std::int64_t lo = bins[0], hi = bins[0];
  for (const std::int64_t b : bins) {
    lo = std::min(lo, b);
    hi = std::max(hi, b);
  }
  for (const Line& o : lines) {
    if (&o == &l || o.id < 0 || !o.geom.matchable || o.fit.degenerate) continue;  // established lines only
    const double c = l.fit.dx * o.fit.dx + l.fit.dy * o.fit.dy;
    if (!((c < 0 ? -c : c) < rule.cos_merge_angle)) continue;  // nearly parallel: merging's business
    // Where o's line crosses this one, along this one from m.
    const Point2 mo = line_midpoint(o.geom, now);
    const double ud = o.geom.ux * l.fit.dx + o.geom.uy * l.fit.dy;  // sin of the angle between them
    const double at = (o.geom.ux * (mo.x - m.x) + o.geom.uy * (mo.y - m.y)) / ud;
    const double rx = m.x + at * l.fit.dx - mo.x, ry = m.y + at * l.fit.dy - mo.y;
    if (!(rx * rx + ry * ry < o.geom.reach * o.geom.reach)) continue;  // beyond o's reach: it takes no events there
    const double half = rule.band / (ud < 0 ? -ud : ud) + rule.bin_px;
    const std::int64_t b0 = std::max(lo, bin_of(at - half, rule.bin_px));
    const std::int64_t b1 = std::min(hi, bin_of(at + half, rule.bin_px));
    for (std::int64_t b = b0; b <= b1; ++b) bins.push_back(b);
  }
  BinRun run = longest_run_of_bins(bins, max_empty, s.runs);
  std::int64_t first = run.last + 1, last = run.first - 1;
  for (std::size_t i = 0; i < own; ++i) {
    const std::int64_t b = bins[i];
    if (b < run.first || b > run.last) continue;
    first = std::min(first, b);
    last = std::max(last, b);
  }
  if (first > last) return BinRun{};
  return BinRun{first, last};
}

}  // namespace pltrack
