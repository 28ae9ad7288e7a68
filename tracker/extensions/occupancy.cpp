#include "tracker/extensions/occupancy.hpp"

namespace pltrack {

bool run_occupied(const BinRun& run, double min_occupancy, LineScratch& s) {
  if (!(min_occupancy > 0) || run.bins() <= 0) return true;
  s.occupied.assign(static_cast<std::size_t>(run.bins()), false);
  std::int64_t filled = 0;
  for (std::size_t i = 0; i < s.own_bins; ++i) {
    const std::int64_t b = s.bins[i];
    if (b < run.first || b > run.last) continue;
    const auto k = static_cast<std::size_t>(b - run.first);
    if (!s.occupied[k]) ++filled;
    s.occupied[k] = true;
  }
  return static_cast<double>(filled) >= min_occupancy * static_cast<double>(run.bins());
}

}  // namespace pltrack
