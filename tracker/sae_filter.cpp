#include "tracker/sae_filter.hpp"

#include <algorithm>

namespace pltrack {

// Written for speed, equal to the spec's wording: a neighbour counts when
// e.t - t_cell <= max_age, i.e. t_cell >= e.t - max_age (exact: no time is
// near the int64 limits, kNever included). The window is counted without
// branches, e's own cell is taken back out afterwards, and the count stops
// at the first row that reaches min_count (it never decreases).
bool filter_verdict(const Surface& sae, const Event& e, const FilterParams& fp) {
  const int p = e.p;
  const SensorSize& s = sae.size();
  const std::size_t width = static_cast<std::size_t>(s.width);
  const std::size_t centre = static_cast<std::size_t>(e.y) * width + e.x;
  const Micros* plane = sae.plane(p);
  if (e.t - plane[centre] < fp.refractory_same_us) return false;
  if (e.t - sae.plane(1 - p)[centre] < fp.refractory_opposite_us) return false;
  const Micros oldest = e.t - fp.max_age_us;
  const int x0 = std::max(0, e.x - fp.radius), x1 = std::min(s.width - 1, e.x + fp.radius);
  const int y0 = std::max(0, e.y - fp.radius), y1 = std::min(s.height - 1, e.y + fp.radius);
  const int need = fp.min_count + (plane[centre] >= oldest ? 1 : 0);
  int count = 0;
  for (int y = y0; y <= y1; ++y) {
    const Micros* row = plane + static_cast<std::size_t>(y) * width;
    for (int x = x0; x <= x1; ++x) count += row[x] >= oldest ? 1 : 0;
    if (count >= need) return true;
  }
  return false;
}

}  // namespace pltrack
