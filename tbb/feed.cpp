#include "tbb/feed.hpp"

#include "tbb/handoff.hpp"

#include <oneapi/tbb/parallel_pipeline.h>

#include <vector>

namespace pltrack {
namespace {

// One batch in flight through the stages.
struct Slot {
  EventBatch events;
  std::vector<std::uint8_t> pass;
};

// Decoding, filtering, tracking: one batch each, the next one queued.
constexpr std::size_t kSlots = 4;

// A stage hands its batch and its own state to the next stage, or to its
// next run, which may be on another thread: for TSan both are hand-overs
// (also when the stage throws: the pipeline then hands the exception on).
struct Stage {
  handoff::JoinAtExit joined;  // destroyed last: end_task, then joined
  handoff::TaskScope task;
};

}  // namespace

void feed_pipelined(io::EventReader& reader, Tracker& tracker, TbbBackend& backend, std::size_t read_size,
                    const std::function<void(const EventBatch&)>& before_push,
                    const std::function<void()>& after_push) {
  // At most kSlots batches are alive at once, so slot k % kSlots is free
  // again by the time batch k is read.
  std::vector<Slot> slots(kSlots);
  std::size_t next = 0;
  using oneapi::tbb::filter_mode;
  using oneapi::tbb::flow_control;
  using oneapi::tbb::make_filter;
  const auto read = [&](flow_control& fc) -> Slot* {
    const Stage stage;
    Slot& s = slots[next++ % kSlots];
    const bool more = reader.next_batch(s.events, read_size);
    if (!more) fc.stop();
    return more ? &s : nullptr;
  };
  const auto filter = [&](Slot* s) {
    const Stage stage;
    backend.filter_ahead(s->events, s->pass);
    return s;
  };
  const auto track = [&](Slot* s) {
    const Stage stage;
    if (!s->events.empty()) {  // push() would not take the verdicts of an empty batch
      if (before_push) before_push(s->events);
      backend.use_verdicts(&s->pass);
      tracker.push(s->events);
      if (after_push) after_push();
    }
  };
  const auto stages = make_filter<void, Slot*>(filter_mode::serial_in_order, read) &
                      make_filter<Slot*, Slot*>(filter_mode::serial_in_order, filter) &
                      make_filter<Slot*, void>(filter_mode::serial_in_order, track);
  const auto run = [&] { oneapi::tbb::parallel_pipeline(kSlots, stages); };
  handoff::publish();  // after the stages are built: their threads read them
  const handoff::JoinAtExit joined;  // also when a stage's exception comes back
  backend.arena().execute(run);
}

}  // namespace pltrack
