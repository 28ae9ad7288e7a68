#include "render/event_window.hpp"

#include <stdexcept>

namespace pltrack::render {

EventWindow::EventWindow(io::EventReader& reader, Micros window_us, std::size_t read_batch)
    : reader_(reader), window_us_(window_us), read_batch_(read_batch) {
  if (window_us <= 0) throw std::invalid_argument("the event window must be positive");
}

bool EventWindow::fill_pending() {
  if (pending_pos_ < pending_.size()) return true;
  if (reader_done_) return false;
  pending_pos_ = 0;
  if (!reader_.next_batch(pending_, read_batch_)) {
    reader_done_ = true;
    return false;
  }
  return true;
}

std::optional<Micros> EventWindow::first_time() {
  if (!events_.empty()) return events_.front().t;
  if (!fill_pending()) return std::nullopt;
  return pending_.t[pending_pos_];
}

void EventWindow::advance(Micros t_end) {
  const Micros t_start = t_end - window_us_;
  while (!events_.empty() && events_.front().t <= t_start) events_.pop_front();
  // Events already older than the window (a jump ahead, --from) are never stored.
  while (fill_pending() && pending_.t[pending_pos_] <= t_end) {
    last_time_ = pending_.t[pending_pos_];
    if (last_time_ > t_start) events_.push_back(pending_[pending_pos_]);
    ++pending_pos_;
    ++read_count_;
  }
}

}  // namespace pltrack::render
