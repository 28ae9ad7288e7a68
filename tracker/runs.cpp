#include "tracker/runs.hpp"

#include <algorithm>

namespace pltrack {
namespace {

// The scan over the occupied bins in ascending order, shared by both ways of
// finding them. `next(b)` gives the next occupied bin or false.
template <class Next>
BinRun scan_runs(std::int64_t first_bin, int max_empty, Next&& next) {
  BinRun cur{first_bin, first_bin};
  BinRun best = cur;
  std::int64_t b = 0;
  while (next(b)) {
    if (b - cur.last - 1 <= max_empty) {
      cur.last = b;
    } else {
      cur = {b, b};
    }
    if (cur.bins() > best.bins()) best = cur;
  }
  return best;
}

}  // namespace

BinRun longest_run(const std::vector<double>& s, double bin_px, int max_empty, std::vector<std::int64_t>& scratch) {
  std::vector<std::int64_t> bins(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) bins[i] = bin_of(s[i], bin_px);
  return longest_run_of_bins(bins, max_empty, scratch);
}

BinRun longest_run_of_bins(const std::vector<std::int64_t>& bins, int max_empty, std::vector<std::int64_t>& scratch) {
  if (bins.empty()) return BinRun{};
  std::int64_t lo = bins[0], hi = lo;
  for (const std::int64_t b : bins) {
    lo = std::min(lo, b);
    hi = std::max(hi, b);
  }
  return longest_run_of_bins(bins, lo, hi, max_empty, scratch);
}

BinRun longest_run_of_bins(const std::vector<std::int64_t>& bins, std::int64_t lo, std::int64_t hi, int max_empty,
                           std::vector<std::int64_t>& scratch) {
  const std::size_t n = bins.size();
  // Projections of a line's events span at most the sensor diagonal, so the
  // bins nearly always fit a small bitmap: marking and scanning it costs
  // O(n + range) where sorting cost O(n log n) (the check's main cost).
  // Both ways visit the same occupied bins in the same order.
  const std::uint64_t range = static_cast<std::uint64_t>(hi - lo) + 1;
  if (range <= 8 * n + 4096) {
    const std::size_t words = static_cast<std::size_t>((range + 63) / 64);
    scratch.assign(words, 0);
    for (const std::int64_t b : bins) {
      const auto off = static_cast<std::uint64_t>(b - lo);
      scratch[off >> 6] = static_cast<std::int64_t>(static_cast<std::uint64_t>(scratch[off >> 6]) | (std::uint64_t{1} << (off & 63)));
    }
    std::uint64_t pos = 1;  // bit 0 (bin lo) is the first run's start
    return scan_runs(lo, max_empty, [&](std::int64_t& b) {
      while (pos < range) {
        const std::size_t w = static_cast<std::size_t>(pos >> 6);
        const auto word = static_cast<std::uint64_t>(scratch[w]) >> (pos & 63);
        if (word != 0) {
          pos += static_cast<std::uint64_t>(__builtin_ctzll(word));
          b = lo + static_cast<std::int64_t>(pos);
          ++pos;
          return true;
        }
        pos = (static_cast<std::uint64_t>(w) + 1) << 6;
      }
      return false;
    });
  }
  scratch = bins;
  std::sort(scratch.begin(), scratch.end());
  scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
  std::size_t i = 1;
  return scan_runs(scratch[0], max_empty, [&](std::int64_t& b) {
    if (i >= scratch.size()) return false;
    b = scratch[i++];
    return true;
  });
}

}  // namespace pltrack
