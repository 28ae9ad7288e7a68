// A stream of event batches: what a reader is to the tracker, whatever the
// format or the transport (a file, a pipe, a socket, a simulator).
#pragma once

#include <cstddef>

#include "core/events.hpp"

namespace pltrack {

class BatchSource {
 public:
  virtual ~BatchSource() = default;
  // Clears `out`, then appends up to `max_events` next events (max_events > 0).
  // Returns false when the stream is exhausted and `out` stays empty. A
  // source may return a batch with no events but a time_floor (the stream's
  // time has passed it, io::ReaderOptions::time_markers).
  virtual bool next_batch(EventBatch& out, std::size_t max_events) = 0;
  // A live stream (standard input): a batch is what has arrived, however
  // few events. A backend that decodes ahead on another thread reads such
  // a stream itself, since ahead it would cut it into ever smaller batches.
  virtual bool live() const { return false; }
};

}  // namespace pltrack
