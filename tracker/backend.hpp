// A backend computes the per-event verdicts (filter pass, matching lines and
// clusters) and hands them to the shared sequential commit of TrackerCore.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "core/batch_source.hpp"
#include "core/events.hpp"
#include "tracker/parallel_loop.hpp"
#include "tracker/tracker_core.hpp"

namespace pltrack {

// One figure a backend reports about its run (device, counters, time split).
// pipeline/ writes them into the summary and the CLI's stderr line.
struct BackendFigure {
  std::string name;
  std::variant<std::uint64_t, std::int64_t, double, std::string> value;
};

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
  // The end of the stream, before the last ticks: a backend finishes what
  // it started (the OpenCL runtime coming up on another thread) and throws
  // what went wrong there.
  virtual void finish() {}
  // Backend-specific figures for the summary, in the order to report them.
  virtual std::vector<BackendFigure> figures() const { return {}; }
  // Where the tracker core runs the per-line parts of its ticks
  // (TrackerCore::set_parallel_loop); nullptr: on the calling thread. Called
  // once, when the Tracker is built; the loop must outlive the backend's use.
  virtual ParallelLoop* parallel_loop() { return nullptr; }

  // How a whole stream reaches the tracker. `track` hands one batch to the
  // tracker (Tracker::push, with the caller's bookkeeping around it); it
  // must be called for the batches of `source` (read in chunks of
  // `read_size`), in stream order, on the calling thread, and an exception
  // of the source must reach the caller after the batches before it were
  // tracked. The default reads a batch, tracks it, reads the next. A
  // backend may read and prepare batches ahead on other threads (tbb: the
  // decoding and filtering of the next chunks while this thread tracks).
  using TrackBatch = std::function<void(const EventBatch&)>;
  virtual void feed(BatchSource& source, std::size_t read_size, const TrackBatch& track) {
    EventBatch batch;
    while (source.next_batch(batch, read_size)) track(batch);
  }
};

}  // namespace pltrack
