// Extension init_min_occupancy: clutter at initialization. A line's events
// cover its whole length; texture that happens to line up is a chain of
// blobs. An INITIALIZING line whose connected run has fewer non-empty bins
// than this fraction of its bins is deleted instead of becoming ACTIVE.
// 0: off.
#pragma once

#include "tracker/line_scratch.hpp"
#include "tracker/runs.hpp"

namespace pltrack {

// Whether enough of the run's bins hold events of the line's own, reading
// the bins of the connected run that found it (s.bins[0, s.own_bins): a
// bridged crossing is not support).
bool run_occupied(const BinRun& run, double min_occupancy, LineScratch& s);

}  // namespace pltrack
