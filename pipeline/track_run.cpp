#include "pipeline/track_run.hpp"

#include <algorithm>
#include <chrono>
#include <vector>
#include <stdexcept>
#include <variant>

#include "core/batching.hpp"
#include "io/file.hpp"
#include "io/json.hpp"
#include "pipeline/delay_histogram.hpp"
#include "pipeline/params_json.hpp"
#include "pipeline/recorder.hpp"
#include "tracker/tracker.hpp"

namespace pltrack {

namespace {

// The figures' members, formatted as every other summary member.
void add_figures(io::JsonObject& j, const std::vector<BackendFigure>& figures) {
  for (const BackendFigure& f : figures) {
    std::visit([&](const auto& v) { j.add(f.name, v); }, f.value);
  }
}

}  // namespace

std::string figures_text(const std::vector<BackendFigure>& figures) {
  std::string out;
  for (const BackendFigure& f : figures) {
    if (!out.empty()) out += ", ";
    out += f.name + "=";
    // Strings as they are, numbers formatted as in the summary.
    if (const auto* text = std::get_if<std::string>(&f.value)) {
      out += *text;
    } else {
      out += std::visit([](const auto& v) { return io::json_value(v); }, f.value);
    }
  }
  return out;
}

namespace {

std::string summary_json(const TrackOptions& o, std::string_view format, SensorSize sensor,
                         const io::ReadCounts& dropped, const Tracker& tracker, const RunRecorder& rec,
                         const TrackFigures& f) {
  const CoreCounts& c = tracker.core().counts();
  const LifetimeFigures life = rec.lifetimes().figures();
  io::JsonObject labels;
  for (int l = 0; l < 5; ++l) labels.add(label_name(static_cast<Label>(l)), c.by_label[l]);
  io::JsonObject j;
  j.add("input", o.input)
      .add("format", format)
      .add("width", sensor.width)
      .add("height", sensor.height)
      .add("backend", tracker.backend().name())
      .add("batch", static_cast<std::uint64_t>(o.batch))
      .add("hibernation", o.params.hibernation)
      .add("events", f.events)
      .add("events_passed_filter", f.passed_filter)
      .raw("labels", labels.str())
      .add("dropped_outside", dropped.dropped_outside)
      .add("dropped_backwards", dropped.dropped_backwards)
      .add("dropped_incomplete", dropped.dropped_incomplete)
      .add("clusters_created", c.clusters_created)
      .add("lines_created", c.lines_created)
      .add("promotions_merged", c.promotions_merged)
      .add("promotions_failed", c.promotions_failed)
      .add("lines_with_id", f.lines_with_id)
      .add("mean_lifetime_s", life.mean_s)
      .add("median_lifetime_s", life.median_s)
      .add("max_lifetime_s", life.max_s)
      .add("track_rows", f.track_rows)
      .add("ticks", c.ticks)
      .add("check_ticks", c.check_ticks);
  add_figures(j, tracker.backend().figures());
  // Only when set (summaries without it keep their bytes): time words decided ticks too.
  if (o.reader.time_markers) j.add("time_markers", true);
  j.raw("params", params_to_json(o.params));
  // Timing last: everything before it is deterministic.
  j.add("wall_s", f.wall_s).add("events_per_s", f.events_per_s, 1);
  // Live input only (files keep their summary bytes): the delay figures.
  if (o.input == io::kStdinPath) {
    j.add("delay_chunks", f.delay_chunks)
        .add("delay_median_ms", f.delay_median_s * 1e3, 3)
        .add("delay_p99_ms", f.delay_p99_s * 1e3, 3);
  }
  // Overload mode only: what was shed depends on the timing.
  if (o.max_lag_ms > 0) j.add("shed_events", f.shed_events).add("shed_batches", f.shed_batches);
  return j.str();
}

// Hands every label and row to the recorder and to the caller's observer.
class Tee final : public TrackerObserver {
 public:
  Tee(TrackerObserver& first, TrackerObserver* second) : first_(first), second_(second) {}
  void on_label(std::uint64_t index, Label label, std::int64_t object) override {
    first_.on_label(index, label, object);
    if (second_) second_->on_label(index, label, object);
  }
  bool wants_labels() const override { return first_.wants_labels() || (second_ && second_->wants_labels()); }
  void on_track(const TrackRow& row) override {
    first_.on_track(row);
    if (second_) second_->on_track(row);
  }
  void on_check_done(Micros t) override {
    first_.on_check_done(t);
    if (second_) second_->on_check_done(t);
  }

 private:
  TrackerObserver& first_;
  TrackerObserver* second_;
};

// Median and 99th percentile (nearest rank) of the delays.
void delay_figures(const DelayHistogram& d, TrackFigures& f) {
  f.delay_chunks = d.count();
  f.delay_median_s = d.quantile(0.5);
  f.delay_p99_s = d.quantile(0.99);
}

}  // namespace

struct TrackRun::State {
  State(const TrackOptions& o, SensorSize s, TrackerObserver* also)
      : options(o),
        sensor(s),
        recorder(o.tracks_path, o.labels_path),
        tee(recorder, also),
        tracker(s, o.params, keep(BackendFactory(o.backend_options).make(o.backend, s, o.params)), &tee, o.batch) {}

  // Remembers the backend the tracker will own (feed() asks it how to read).
  std::unique_ptr<Backend> keep(std::unique_ptr<Backend> b) {
    driven = b.get();
    return b;
  }

  // Before the tracker sees a batch: the time origin of --relative-time
  // (rows of that batch already use it) and the progress line.
  void before_push(const EventBatch& b) {
    arrived = std::chrono::steady_clock::now();
    rows_before = recorder.track_rows();
    if (pushed == 0 && !b.empty() && options.relative_time) recorder.set_relative_time(b.t[0]);
    if (!b.empty()) {
      if (pushed == 0) first_t = b.t.front();
      last_t = b.t.back();
    }
    pushed += b.size();
    if (options.progress) options.progress(pushed);
  }
  // After it: live outputs (--tracks -) get the rows of the chunk now, and
  // the time from the chunk's arrival to its rows is one delay sample.
  void after_push() {
    recorder.flush_live();
    if (recorder.track_rows() != rows_before) {
      delays.add(std::chrono::duration<double>(std::chrono::steady_clock::now() - arrived).count());
    }
  }

  TrackOptions options;
  SensorSize sensor;
  RunRecorder recorder;
  Tee tee;
  Backend* driven = nullptr;  // owned by tracker
  Tracker tracker;
  std::uint64_t pushed = 0;
  Micros first_t = 0, last_t = 0;
  std::chrono::steady_clock::time_point start;
  std::chrono::steady_clock::time_point arrived;  // of the chunk being tracked
  std::uint64_t rows_before = 0;
  DelayHistogram delays;  // s, per chunk that produced rows

  // Live overload (options.max_lag_ms): whether a chunk just read comes too
  // far behind the stream. The stream's clock is estimated as
  // speed * wall + offset, with offset the largest t - speed * wall seen at
  // an arrival (an event cannot arrive before its time, so the estimate
  // approaches the true clock from below as fresh chunks come).
  bool behind(const EventBatch& b) {
    if (b.empty()) return false;
    const double speed = options.stream_speed;
    const double wall_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    const double offset = static_cast<double>(b.t.back()) - speed * wall_us;
    if (!have_offset || offset > stream_offset) stream_offset = offset;
    have_offset = true;
    const double lag_ms = (speed * wall_us + stream_offset - static_cast<double>(b.t.front())) / speed / 1000.0;
    // Shedding starts beyond the bound and goes on until the tracker has
    // caught up (half the bound): it then has room before the next shedding.
    shedding = lag_ms > (shedding ? options.max_lag_ms / 2 : options.max_lag_ms);
    return shedding;
  }
  bool shedding = false;
  bool have_offset = false;
  double stream_offset = 0;  // us
  std::uint64_t shed_events = 0, shed_batches = 0;
};

TrackRun::TrackRun(const TrackOptions& o, SensorSize sensor, TrackerObserver* also) {
  o.params.validate();
  s_ = std::make_unique<State>(o, sensor, also);
  // Wall time is measured around the algorithm, never used inside it.
  s_->start = std::chrono::steady_clock::now();
}

TrackRun::~TrackRun() = default;

void TrackRun::push(const EventBatch& events) {
  s_->before_push(events);
  s_->tracker.push(events);
  s_->after_push();
}

void TrackRun::feed(io::EventReader& reader, std::size_t read_size) {
  if (s_->options.max_lag_ms > 0) {
    // Overload mode: each chunk is judged as it arrives, before anything
    // (the filter included) has seen it, so the chunks are read here, one
    // after the other, whatever the backend (the tbb backend then filters
    // in prepare() instead of ahead).
    // Small chunks: each is judged on its oldest event, and a chunk taken
    // on is tracked whole (8192 events: 2 ms at 4 M events/s).
    constexpr std::size_t kJudgedChunk = 8192;
    EventBatch batch;
    while (reader.next_batch(batch, std::min(read_size, kJudgedChunk))) {
      if (!s_->behind(batch)) {
        push(batch);
        continue;
      }
      s_->before_push(batch);
      s_->tracker.shed(batch);
      s_->shed_events += batch.size();
      ++s_->shed_batches;
    }
    return;
  }
  // The backend decides how the stream is read and tracked (the tbb backend
  // decodes and filters ahead on another thread); every batch comes back here.
  s_->driven->feed(reader, read_size, [&](const EventBatch& b) { push(b); });
}

TrackFigures TrackRun::finish(std::string_view format, const io::ReadCounts& counts) {
  Tracker& tracker = s_->tracker;
  tracker.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - s_->start).count();

  TrackFigures f;
  const CoreCounts& c = tracker.core().counts();
  f.events = c.events;
  f.passed_filter = c.events - c.by_label[static_cast<int>(Label::Filtered)];
  const LifetimeFigures life = s_->recorder.lifetimes().figures();
  f.lines_with_id = life.ids;
  f.mean_lifetime_s = life.mean_s;
  f.median_lifetime_s = life.median_s;
  f.wall_s = wall;
  f.events_per_s = wall > 0 ? static_cast<double>(f.events) / wall : 0.0;
  f.track_rows = s_->recorder.track_rows();
  f.first_t = s_->first_t;
  f.last_t = s_->last_t;
  delay_figures(s_->delays, f);
  f.shed_events = s_->shed_events;
  f.shed_batches = s_->shed_batches;
  f.summary_json = summary_json(s_->options, format, s_->sensor, counts, tracker, s_->recorder, f);
  f.backend_figures = tracker.backend().figures();
  s_->recorder.commit();
  if (!s_->options.summary_path.empty()) io::write_file_atomic(s_->options.summary_path, f.summary_json + "\n");
  return f;
}

TrackFigures run_track(const TrackOptions& o, TrackerObserver* also) {
  o.params.validate();
  auto reader = io::open_events(o.input, o.reader);
  TrackRun run(o, reader->sensor(), also);
  run.feed(*reader, read_chunk_for(o.batch));
  return run.finish(io::format_name(reader->format()), reader->counts());
}

}  // namespace pltrack
