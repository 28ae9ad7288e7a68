// The events of a sliding time window (t_end - window, t_end], pulled from a
// reader batch by batch: memory is one window of events plus one read
// batch, whatever the input's length.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

#include "core/batching.hpp"
#include "core/events.hpp"
#include "io/reader.hpp"

namespace pltrack::render {

class EventWindow {
 public:
  EventWindow(io::EventReader& reader, Micros window_us, std::size_t read_batch = kDefaultReadChunk);

  // Time of the stream's first event (reads the first batch); nothing if empty.
  std::optional<Micros> first_time();
  // Moves the window's end to t_end (non-decreasing between calls).
  void advance(Micros t_end);
  const std::deque<Event>& events() const { return events_; }
  // True when the reader is exhausted and no event after the window's end is left.
  bool finished() const { return reader_done_ && pending_pos_ >= pending_.size(); }
  // Time of the latest event moved into the window (or skipped as too old).
  Micros last_time() const { return last_time_; }
  std::uint64_t read_count() const { return read_count_; }

 private:
  bool fill_pending();

  io::EventReader& reader_;
  Micros window_us_;
  std::size_t read_batch_;
  EventBatch pending_;  // read, not yet in the window
  std::size_t pending_pos_ = 0;
  bool reader_done_ = false;
  std::deque<Event> events_;
  Micros last_time_ = kNever;
  std::uint64_t read_count_ = 0;
};

}  // namespace pltrack::render
