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
inline std::int64_t floor_to_int(double q);  // floor(q), for q in the int64 range

// The longest run of bins over the projections `s` (px along the line): a run
// starts and ends with a non-empty bin and never holds more than `max_empty`
// consecutive empty bins. Ties go to the run with the lowest bins. An empty
// input gives a run of 0 bins. `scratch` avoids allocation across calls.
BinRun longest_run(const std::vector<double>& s, double bin_px, int max_empty, std::vector<std::int64_t>& scratch);

// The same over bins already computed (any order, repeats allowed).
BinRun longest_run_of_bins(const std::vector<std::int64_t>& bins, int max_empty, std::vector<std::int64_t>& scratch);
// The same when the smallest and largest of the bins are known (bins not empty).
BinRun longest_run_of_bins(const std::vector<std::int64_t>& bins, std::int64_t lo, std::int64_t hi, int max_empty,
                           std::vector<std::int64_t>& scratch);

}  // namespace pltrack

#include <cmath>

// floor(s / bin_px) without the libm call: truncation, one down for negative
// non-integers. Equal to std::floor for every quotient an int64 holds (above
// 2^53 every double is an integer, so the conversion back is exact).
inline std::int64_t pltrack::floor_to_int(double q) {
  const auto i = static_cast<std::int64_t>(q);
  // Subtracting the comparison, not a branch on it: a line's events lie on
  // both sides of its midpoint at random, and the branch mispredicted.
  return i - static_cast<std::int64_t>(q < static_cast<double>(i));
}

inline std::int64_t pltrack::bin_of(double s, double bin_px) { return floor_to_int(s / bin_px); }
