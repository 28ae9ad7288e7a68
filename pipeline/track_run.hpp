// One tracking run over a file: read -> track -> write outputs and summary.
// What `pltrack track` does, callable from C++ (tests, benchmarks).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/batching.hpp"
#include "io/reader.hpp"
#include "pipeline/backends.hpp"
#include "tracker/backend.hpp"
#include "tracker/params.hpp"

namespace pltrack {

struct TrackOptions {
  std::string input;
  io::ReaderOptions reader;
  Params params;
  std::string backend = "auto";  // BackendFactory::resolve
  std::size_t batch = kDefaultMicrobatch;  // max events per microbatch (core/batching.hpp)
  BackendOptions backend_options;
  std::string tracks_path;      // empty: not written; "-": standard output, per tick
  std::string labels_path;
  std::string summary_path;
  bool relative_time = false;   // tracks get a last column t_rel_s (seconds since the first event)
  // Live overload (input "-" only; 0: off, every event counts): a read
  // chunk that comes more than this far behind the stream is shed whole
  // before the filter (its events labelled dropped) until the tracker has
  // caught up. "Behind": the stream's clock is estimated from the events'
  // times at their arrival, running stream_speed stream seconds per wall
  // second (1: a camera; `pltrack replay --speed X`: X).
  double max_lag_ms = 0;
  double stream_speed = 1;
  // Called after every read batch with the events tracked so far (the CLI's progress line).
  std::function<void(std::uint64_t events)> progress;
};

struct TrackFigures {
  std::uint64_t events = 0;
  std::uint64_t passed_filter = 0;
  std::uint64_t lines_with_id = 0;
  double mean_lifetime_s = 0;
  double median_lifetime_s = 0;
  double wall_s = 0;
  double events_per_s = 0;
  std::uint64_t track_rows = 0;
  Micros first_t = 0, last_t = 0;  // the stream's first and last event (0, 0 without events)
  // Processing delay: wall time from a read chunk's arrival to the writing
  // of the last rows it produced, over the chunks that produced rows.
  std::uint64_t delay_chunks = 0;
  double delay_median_s = 0;
  double delay_p99_s = 0;
  // Live overload (max_lag_ms): what was shed.
  std::uint64_t shed_events = 0;
  std::uint64_t shed_batches = 0;
  std::string summary_json;  // what --summary writes
  std::vector<BackendFigure> backend_figures;  // the backend's own figures (also in the summary)
};

// The backend's figures as one line of text, "name=value, ..." (the CLI's stderr line).
std::string figures_text(const std::vector<BackendFigure>& figures);

// `also`, if given, sees every label and track row too (the Python module).
TrackFigures run_track(const TrackOptions& options, TrackerObserver* also = nullptr);

// A run over events the caller hands in, for streams that are not a file
// (the Python module): what run_track does between reading and the summary.
// options.input names the stream in the summary; options.reader is unused.
class TrackRun {
 public:
  TrackRun(const TrackOptions& options, SensorSize sensor, TrackerObserver* also = nullptr);
  ~TrackRun();
  TrackRun(const TrackRun&) = delete;
  TrackRun& operator=(const TrackRun&) = delete;

  // Events in time order, also across calls, inside the sensor.
  void push(const EventBatch& events);
  // Every event of `reader`, in chunks of `read_size` (the tbb backend
  // pipelines decoding and filtering with tracking here).
  void feed(io::EventReader& reader, std::size_t read_size);
  // Ends the stream, writes the outputs named in the options. The summary
  // says the events came in `format` and the reader dropped `counts`.
  TrackFigures finish(std::string_view format, const io::ReadCounts& counts = {});

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace pltrack
