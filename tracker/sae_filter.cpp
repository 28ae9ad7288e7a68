#include "tracker/sae_filter.hpp"

#include <algorithm>

namespace pltrack {

bool filter_verdict(const Surface& sae, const Event& e, const FilterParams& fp) {
  const int p = e.p;
  if (e.t - sae.at(p, e.x, e.y) < fp.refractory_same_us) return false;
  if (e.t - sae.at(1 - p, e.x, e.y) < fp.refractory_opposite_us) return false;
  const SensorSize& s = sae.size();
  const int x0 = std::max(0, e.x - fp.radius), x1 = std::min(s.width - 1, e.x + fp.radius);
  const int y0 = std::max(0, e.y - fp.radius), y1 = std::min(s.height - 1, e.y + fp.radius);
  const Micros* plane = sae.plane(p);
  int count = 0;
  for (int y = y0; y <= y1; ++y) {
    const Micros* row = plane + static_cast<std::size_t>(y) * s.width;
    for (int x = x0; x <= x1; ++x) {
      if ((x != e.x || y != e.y) && e.t - row[x] <= fp.max_age_us) ++count;
    }
  }
  return count >= fp.min_count;
}

}  // namespace pltrack
