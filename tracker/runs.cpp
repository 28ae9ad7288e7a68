#include "tracker/runs.hpp"

#include <algorithm>

namespace pltrack {

BinRun longest_run(const std::vector<double>& s, double bin_px, int max_empty, std::vector<std::int64_t>& bins) {
  BinRun best;
  if (s.empty()) return best;
  bins.clear();
  for (const double v : s) bins.push_back(bin_of(v, bin_px));
  std::sort(bins.begin(), bins.end());
  bins.erase(std::unique(bins.begin(), bins.end()), bins.end());
  BinRun cur{bins[0], bins[0]};
  best = cur;
  for (std::size_t i = 1; i < bins.size(); ++i) {
    if (bins[i] - cur.last - 1 <= max_empty) {
      cur.last = bins[i];
    } else {
      cur = {bins[i], bins[i]};
    }
    if (cur.bins() > best.bins()) best = cur;
  }
  return best;
}

}  // namespace pltrack
