#include "tbb/feed.hpp"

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

}  // namespace

void feed_pipelined(io::EventReader& reader, Tracker& tracker, TbbBackend& backend, std::size_t read_size) {
  // At most kSlots batches are alive at once, so slot k % kSlots is free
  // again by the time batch k is read.
  std::vector<Slot> slots(kSlots);
  std::size_t next = 0;
  using oneapi::tbb::filter_mode;
  using oneapi::tbb::flow_control;
  using oneapi::tbb::make_filter;
  backend.arena().execute([&] {
    oneapi::tbb::parallel_pipeline(
        kSlots,
        make_filter<void, Slot*>(filter_mode::serial_in_order,
                                 [&](flow_control& fc) -> Slot* {
                                   Slot& s = slots[next++ % kSlots];
                                   if (!reader.next_batch(s.events, read_size)) {
                                     fc.stop();
                                     return nullptr;
                                   }
                                   return &s;
                                 }) &
            make_filter<Slot*, Slot*>(filter_mode::serial_in_order,
                                      [&](Slot* s) {
                                        backend.filter_ahead(s->events, s->pass);
                                        return s;
                                      }) &
            make_filter<Slot*, void>(filter_mode::serial_in_order, [&](Slot* s) {
              if (s->events.empty()) return;  // push() would not take the verdicts
              backend.use_verdicts(&s->pass);
              tracker.push(s->events);
            }));
  });
}

}  // namespace pltrack
