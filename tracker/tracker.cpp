#include "tracker/tracker.hpp"

#include <algorithm>
#include <stdexcept>

namespace pltrack {

Tracker::Tracker(SensorSize sensor, const Params& params, std::unique_ptr<Backend> backend, TrackerObserver* observer,
                 std::size_t max_batch)
    : core_(sensor, params, observer), backend_(std::move(backend)), max_batch_(std::max<std::size_t>(1, max_batch)) {
  if (!backend_) throw std::invalid_argument("Tracker needs a backend");
  core_.set_parallel_loop(backend_->parallel_loop());
}

void Tracker::push(const EventBatch& events) {
  push_events(events);
  // Every later event is at or after the floor, so the ticks up to it would
  // run before the next event anyway: running them now changes nothing but
  // when their rows come out. Before the first event the grid has no anchor.
  if (events.time_floor != kNever && core_.anchored()) core_.advance_to(events.time_floor);
}

void Tracker::push_events(const EventBatch& events) {
  if (events.empty()) return;
  backend_->prepare(events);
  std::size_t i = 0;
  const std::size_t n = events.size();
  while (i < n) {
    core_.advance_to(events.t[i]);
    // The microbatch ends before the first event at or after the next tick.
    const Micros tick = core_.next_tick();
    const std::size_t cap = std::min(n, i + max_batch_);
    const auto first_late = std::lower_bound(events.t.begin() + static_cast<long>(i), events.t.begin() + static_cast<long>(cap), tick);
    const std::size_t end = static_cast<std::size_t>(first_late - events.t.begin());
    backend_->process(events, i, end, core_);
    i = end;
  }
}

void Tracker::shed(const EventBatch& events) {
  if (events.empty()) return;
  core_.commit_shed_run(events.size());
  core_.advance_to(events.t.back());
}

void Tracker::finish() {
  backend_->finish();
  core_.finish();
}

}  // namespace pltrack
