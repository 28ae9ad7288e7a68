// Scratch of the per-line work of a check (spec §8.2: connected length,
// trimming), one per ParallelLoop slot, reused so that the checks do not
// allocate. Extensions that look at a line's bins (occupancy, crossings)
// read and extend the same scratch.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pltrack {

struct LineScratch {
  std::vector<std::int64_t> bins;  // of a line's events, in time order; after own_bins: bridged crossings
  std::vector<std::int64_t> runs;  // longest_run_of_bins's scratch
  std::vector<bool> occupied;      // occupancy.hpp
  std::size_t own_bins = 0;        // bins[0, own_bins): the line's own events
  std::vector<double> along;       // the events' projections, px along the line from m(now)
};

}  // namespace pltrack
