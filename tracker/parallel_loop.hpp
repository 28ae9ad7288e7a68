// How TrackerCore may run the per-line parts of its ticks (spec §7, §8):
// each line's fit, projection, runs and trimming read and write only that
// line, so a backend can run them on several threads (tbb/). The results
// never depend on how: an iteration writes only its own line, its own
// result slot and its own scratch, and everything that reads several lines
// (ID hand-over, merges, removals) runs afterwards, in index order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>

namespace pltrack {

class ParallelLoop {
 public:
  using Body = std::function<void(int slot, std::size_t begin, std::size_t end)>;
  virtual ~ParallelLoop() = default;
  // Bodies get a slot in [0, slots()); bodies that run at the same time get
  // different slots (so each may use its own scratch).
  virtual int slots() const = 0;
  // Calls body on ranges [begin, end) that together cover [0, n) exactly
  // once, in any order and on any threads, and returns when all have returned.
  virtual void run(std::size_t n, const Body& body) = 0;
  // Below this much work (about the events the bodies visit; a plane fit
  // counts as 512) the core runs the loop itself: the hand-over would cost
  // more than it saves. Tests use 0 to run every loop through run().
  virtual std::uint64_t min_work() const { return 8192; }
};

}  // namespace pltrack
