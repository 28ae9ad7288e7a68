#include "pipeline/track_run.hpp"

#include <chrono>
#include <stdexcept>
#include <variant>

#include "core/batching.hpp"
#include "io/file.hpp"
#include "io/json.hpp"
#include "pipeline/params_json.hpp"
#include "pipeline/recorder.hpp"
#include "tracker/tracker.hpp"
#ifdef PLTRACK_HAVE_TBB
#include "tbb/feed.hpp"
#include "tbb/tbb_backend.hpp"
#endif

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

std::string summary_json(const TrackOptions& o, const io::EventReader& reader, const Tracker& tracker,
                         const RunRecorder& rec, const TrackFigures& f) {
  const CoreCounts& c = tracker.core().counts();
  const LifetimeFigures life = rec.lifetimes().figures();
  io::JsonObject labels;
  for (int l = 0; l < 5; ++l) labels.add(label_name(static_cast<Label>(l)), c.by_label[l]);
  io::JsonObject j;
  j.add("input", o.input)
      .add("format", io::format_name(reader.format()))
      .add("width", reader.sensor().width)
      .add("height", reader.sensor().height)
      .add("backend", tracker.backend().name())
      .add("batch", static_cast<std::uint64_t>(o.batch))
      .add("hibernation", o.params.hibernation)
      .add("events", f.events)
      .add("events_passed_filter", f.passed_filter)
      .raw("labels", labels.str())
      .add("dropped_outside", reader.counts().dropped_outside)
      .add("dropped_backwards", reader.counts().dropped_backwards)
      .add("dropped_incomplete", reader.counts().dropped_incomplete)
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
  j.raw("params", params_to_json(o.params));
  // Timing last: everything before it is deterministic.
  j.add("wall_s", f.wall_s).add("events_per_s", f.events_per_s, 1);
  return j.str();
}

}  // namespace

TrackFigures run_track(const TrackOptions& o) {
  o.params.validate();
  auto reader = io::open_events(o.input, o.reader);
  const SensorSize sensor = reader->sensor();
  RunRecorder recorder(o.tracks_path, o.labels_path);
  std::unique_ptr<Backend> backend = BackendFactory(o.backend_options).make(o.backend, sensor, o.params);
  Backend* const driven = backend.get();
  Tracker tracker(sensor, o.params, std::move(backend), &recorder, o.batch);

  // Wall time is measured around the algorithm, never used inside it.
  const auto start = std::chrono::steady_clock::now();
  EventBatch batch;
  const std::size_t read_size = read_chunk_for(o.batch);
  std::uint64_t pushed = 0;
  // Before the tracker sees a batch: the time origin of --relative-time
  // (rows of that batch already use it) and the progress line.
  const auto before_push = [&](const EventBatch& b) {
    if (pushed == 0 && o.relative_time) recorder.set_relative_time(b.t[0]);
    pushed += b.size();
    if (o.progress) o.progress(pushed);
  };
#ifdef PLTRACK_HAVE_TBB
  if (auto* tbb_backend = dynamic_cast<TbbBackend*>(driven)) {
    feed_pipelined(*reader, tracker, *tbb_backend, read_size, before_push);  // decoding and filtering overlap tracking
  } else
#endif
  {
    (void)driven;
    while (reader->next_batch(batch, read_size)) {
      before_push(batch);
      tracker.push(batch);
    }
  }
  tracker.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  TrackFigures f;
  const CoreCounts& c = tracker.core().counts();
  f.events = c.events;
  f.passed_filter = c.events - c.by_label[static_cast<int>(Label::Filtered)];
  const LifetimeFigures life = recorder.lifetimes().figures();
  f.lines_with_id = life.ids;
  f.mean_lifetime_s = life.mean_s;
  f.median_lifetime_s = life.median_s;
  f.wall_s = wall;
  f.events_per_s = wall > 0 ? static_cast<double>(f.events) / wall : 0.0;
  f.track_rows = recorder.track_rows();
  f.summary_json = summary_json(o, *reader, tracker, recorder, f);
  f.backend_figures = tracker.backend().figures();
  recorder.commit();
  if (!o.summary_path.empty()) io::write_file_atomic(o.summary_path, f.summary_json + "\n");
  return f;
}

}  // namespace pltrack
