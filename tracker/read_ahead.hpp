// Decoding ahead on a thread of its own: the next input batches are read
// from the source while the calling thread tracks the current one. A
// backend's whole-stream feed (Backend::feed) may use it: the OpenCL
// backend does (its host thread matches and commits while the device
// filters, and the decoding would sit on that same thread). Hand-overs are
// per read batch (tens of thousands of events), never per event.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "core/batch_source.hpp"

namespace pltrack {

class ReadAhead {
 public:
  // Starts reading `source` in batches of `read_size` events, up to `depth`
  // batches (>= 1) ahead of the one the caller holds.
  ReadAhead(BatchSource& source, std::size_t read_size, std::size_t depth);
  // Stops the reading thread after its current batch and waits for it.
  ~ReadAhead();
  ReadAhead(const ReadAhead&) = delete;
  ReadAhead& operator=(const ReadAhead&) = delete;

  // The next batch in stream order (valid until the next call), or nullptr
  // at the end of the stream. The source's exception is rethrown here, at
  // the place in the stream where it happened: every batch before it was
  // returned first.
  const EventBatch* next();

 private:
  struct Slot {
    EventBatch events;
    bool last = false;         // the source had nothing more
    std::exception_ptr error;  // the source's, instead of this batch
  };
  void read();

  BatchSource& source_;
  const std::size_t read_size_;
  std::vector<Slot> slots_;  // a ring: batch k in slot k % size
  std::mutex m_;
  std::condition_variable filled_, freed_;
  std::size_t produced_ = 0;  // batches read (or ended) so far
  std::size_t released_ = 0;  // batches the caller is done with
  bool holding_ = false;      // the caller holds batch released_
  bool stop_ = false;
  std::thread thread_;  // last: starts once the members above exist
};

}  // namespace pltrack
