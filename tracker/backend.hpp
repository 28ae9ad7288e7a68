// A backend computes the per-event verdicts (filter pass, matching lines and
// clusters) and hands them to the shared sequential commit of TrackerCore.
#pragma once

#include <cstddef>
#include <string>

#include "core/events.hpp"
#include "tracker/tracker_core.hpp"

namespace pltrack {

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  // Called once per input batch before its microbatches: a backend may run
  // the filter for the whole batch here (it depends only on the raw stream).
  virtual void prepare(const EventBatch& /*events*/) {}
  // A microbatch: events [begin, end) of the batch last given to prepare(),
  // all earlier than core.next_tick(), with every tick before them run.
  virtual void process(const EventBatch& events, std::size_t begin, std::size_t end, TrackerCore& core) = 0;
  // Backend-specific figures for the summary, as JSON members ("k": v, ...), or empty.
  virtual std::string summary_members() const { return {}; }
};

}  // namespace pltrack
