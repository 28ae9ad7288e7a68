#include "tracker/read_ahead.hpp"

namespace pltrack {

ReadAhead::ReadAhead(BatchSource& source, std::size_t read_size, std::size_t depth)
    : source_(source), read_size_(read_size), slots_(depth + 1), thread_([this] { read(); }) {}

ReadAhead::~ReadAhead() {
  {
    const std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
  }
  freed_.notify_all();
  thread_.join();
}

void ReadAhead::read() {
  for (;;) {
    Slot* s = nullptr;
    {
      std::unique_lock<std::mutex> lock(m_);
      // One slot is the caller's (or about to be): at most size-1 ahead.
      freed_.wait(lock, [&] { return stop_ || produced_ < released_ + slots_.size(); });
      if (stop_) return;
      s = &slots_[produced_ % slots_.size()];
    }
    // Outside the lock: the slot is this thread's until it is published.
    s->error = nullptr;
    s->last = false;
    try {
      s->last = !source_.next_batch(s->events, read_size_);
    } catch (...) {
      s->error = std::current_exception();
    }
    const bool end = s->last || s->error;
    {
      const std::lock_guard<std::mutex> lock(m_);
      ++produced_;
    }
    filled_.notify_one();
    if (end) return;  // nothing is read after the end or an error
  }
}

const EventBatch* ReadAhead::next() {
  std::unique_lock<std::mutex> lock(m_);
  if (holding_) {
    holding_ = false;
    ++released_;
    freed_.notify_one();
  }
  filled_.wait(lock, [&] { return produced_ > released_; });
  Slot& s = slots_[released_ % slots_.size()];
  if (s.error) std::rethrow_exception(s.error);
  if (s.last) return nullptr;
  holding_ = true;
  return &s.events;
}

}  // namespace pltrack
