// Connected runs of projected events (spec §8): the connected length of an
// initializing line and the trimming of an active one share this.
#pragma once

#include <cstdint>
#include <vector>

namespace pltrack {

struct BinRun {
  std::int64_t first = 0;  // first bin of the run (floor(s / bin))
  std::int64_t last = -1;  // last bin, inclusive
  std::int64_t bins() const { return last - first + 1; }
};

inline std::int64_t bin_of(double s, double bin_px);

// The longest run of bins over the projections `s` (px along the line): a run
// starts and ends with a non-empty bin and never holds more than `max_empty`
// consecutive empty bins. Ties go to the run with the lowest bins. An empty
// input gives a run of 0 bins. `scratch` avoids allocation across calls.
BinRun longest_run(const std::vector<double>& s, double bin_px, int max_empty, std::vector<std::int64_t>& scratch);

}  // namespace pltrack

#include <cmath>

inline std::int64_t pltrack::bin_of(double s, double bin_px) { return static_cast<std::int64_t>(std::floor(s / bin_px)); }
