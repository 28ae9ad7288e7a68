// The commit loops' walk over a run of events with their filter verdicts.
// A third or more of the events fail the filter in no pattern a branch
// predictor learns, so the walk does not branch on the verdict: the passed
// events are listed first (without a branch), and the rejected ones between
// them are committed as runs; when nobody records labels, only their number
// matters, and they are summed and committed once at the end (per-run
// updates of the core's two adjacent counters stalled on store forwarding).
// The result is that of commit_rejected / on_passed event by event.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tracker/tracker_core.hpp"

namespace pltrack {

// Calls on_passed(i) for every i in [begin, end) whose verdict pass[i - begin]
// is nonzero, in order, and commits the other events to core as rejected.
// `scratch` is reused between calls (in pieces, so it stays small and 32-bit).
template <class OnPassed>
void for_each_passed(const std::uint8_t* pass, std::size_t begin, std::size_t end, TrackerCore& core,
                     std::vector<std::uint32_t>& scratch, OnPassed&& on_passed) {
  constexpr std::size_t kPiece = std::size_t{1} << 16;
  scratch.resize(std::min(kPiece, end - begin));
  std::uint32_t* listed = scratch.data();
  const bool in_order = core.labels_wanted();
  std::size_t next = begin;    // the first event not committed yet
  std::uint64_t rejected = 0;  // not committed yet (without labels)
  for (std::size_t from = begin; from < end; from += kPiece) {
    const std::size_t n = std::min(kPiece, end - from);
    std::size_t count = 0;
    for (std::size_t k = 0; k < n; ++k) {
      listed[count] = static_cast<std::uint32_t>(k);
      count += pass[from - begin + k] != 0;
    }
    for (std::size_t j = 0; j < count; ++j) {
      const std::size_t i = from + listed[j];
      if (in_order) {
        core.commit_rejected_run(i - next);
      } else {
        rejected += i - next;
      }
      next = i + 1;
      on_passed(i);
    }
  }
  core.commit_rejected_run(rejected + (end - next));
}

}  // namespace pltrack
