#include "pipeline/track_run.hpp"

#include <chrono>
#include <stdexcept>

#include "io/file.hpp"
#include "io/json_writer.hpp"
#include "pipeline/recorder.hpp"
#include "reference/reference_backend.hpp"
#include "tracker/tracker.hpp"
#ifdef PLTRACK_HAVE_OPENCL
#include "host/opencl_backend.hpp"
#endif
#ifdef PLTRACK_HAVE_TBB
#include "tbb/feed.hpp"
#include "tbb/tbb_backend.hpp"
#endif

namespace pltrack {

std::string available_backends() {
  std::string names = "reference";
#ifdef PLTRACK_HAVE_TBB
  names += ", tbb";
#endif
#ifdef PLTRACK_HAVE_OPENCL
  names += ", opencl";
#endif
  return names;
}

std::unique_ptr<Backend> make_backend(const std::string& name, SensorSize sensor, const Params& params,
                                      const TrackOptions& options) {
  if (name == "reference") return std::make_unique<ReferenceBackend>(sensor, params);
#ifdef PLTRACK_HAVE_TBB
  if (name == "tbb") {
    TbbOptions to;
    to.threads = options.threads;
    return std::make_unique<TbbBackend>(sensor, params, to);
  }
#endif
#ifdef PLTRACK_HAVE_OPENCL
  if (name == "opencl") {
    opencl::RuntimeOptions ro;
    ro.device = options.device;
    ro.kernels_dir = options.kernels_dir;
    return std::make_unique<opencl::OpenClBackend>(opencl::make_runtime(ro), sensor, params);
  }
#endif
  throw std::invalid_argument("unknown backend \"" + name + "\" (available: " + available_backends() + ")");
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
  j.members(tracker.backend().summary_members());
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
  std::unique_ptr<Backend> backend = make_backend(o.backend, sensor, o.params, o);
  Backend* const driven = backend.get();
  Tracker tracker(sensor, o.params, std::move(backend), &recorder, o.batch);

  // Wall time is measured around the algorithm, never used inside it.
  const auto start = std::chrono::steady_clock::now();
  EventBatch batch;
  const std::size_t read_size = std::max<std::size_t>(o.batch, 1 << 16);
#ifdef PLTRACK_HAVE_TBB
  if (auto* tbb_backend = dynamic_cast<TbbBackend*>(driven)) {
    feed_pipelined(*reader, tracker, *tbb_backend, read_size);  // decoding and filtering overlap tracking
  } else
#endif
  {
    (void)driven;
    while (reader->next_batch(batch, read_size)) tracker.push(batch);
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
  f.backend_members = tracker.backend().summary_members();
  recorder.commit();
  if (!o.summary_path.empty()) io::write_file_atomic(o.summary_path, f.summary_json + "\n");
  return f;
}

}  // namespace pltrack
