// The tracker as a user sees it: push events in any batch size, get labels
// and track rows through an observer. It cuts the input into microbatches
// that never cross a refit tick and hands them to the backend.
#pragma once

#include <cstddef>
#include <memory>

#include "core/batching.hpp"
#include "tracker/backend.hpp"
#include "tracker/tracker_core.hpp"

namespace pltrack {

class Tracker {
 public:
  // max_batch: the most events in one microbatch (>= 1).
  Tracker(SensorSize sensor, const Params& params, std::unique_ptr<Backend> backend, TrackerObserver* observer,
          std::size_t max_batch = kDefaultMicrobatch);

  // Events must be in time order, also across calls, and inside the sensor;
  // no later event is earlier than a batch's time_floor (if it has one):
  // the ticks up to the floor run now.
  void push(const EventBatch& events);
  // Events in their place in the stream that the tracker is not to see
  // (live overload): labelled Dropped, unfiltered, untracked. Time goes on:
  // the ticks up to the last of them run (an eventless stretch), so their
  // rows come now, not after the shedding.
  void shed(const EventBatch& events);
  void finish();

  const TrackerCore& core() const { return core_; }
  const Backend& backend() const { return *backend_; }

 private:
  void push_events(const EventBatch& events);

  TrackerCore core_;
  std::unique_ptr<Backend> backend_;
  std::size_t max_batch_;
};

}  // namespace pltrack
