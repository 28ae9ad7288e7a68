// The public API (include/pltrack/pltrack.hpp) over the pipeline's run: the
// same TrackRun as the CLI and the Python module, so the same bytes.
#include "pltrack/pltrack.hpp"

#include <fstream>
#include <sstream>

#include "io/input_error.hpp"
#include "io/reader.hpp"
#include "io/ros_event_messages.hpp"
#include "io/validator.hpp"
#include "pipeline/backends.hpp"
#include "pipeline/params_json.hpp"
#include "pipeline/recorder.hpp"
#include "pipeline/track_run.hpp"

namespace pltrack::api {
namespace {

// What errors of the layers below become: one exception type, their message.
template <class F>
auto translating(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Error&) {
    throw;
  } catch (const io::InputError& e) {
    throw Error(e.what());
  } catch (const std::exception& e) {
    throw Error(e.what());
  }
}

TrackOptions track_options(const Options& o) {
  TrackOptions t;
  t.params = preset_params(o.preset.empty() ? kDefaultPreset : o.preset);
  if (!o.params_file.empty()) {
    std::ifstream in(o.params_file);
    if (!in) throw Error("cannot read parameter file " + o.params_file);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    // A summary read back with the default preset starts from the spec, as --params does.
    t.params = params_from(o.preset.empty() ? nullptr : o.preset.c_str(), &text, o.params_file);
  }
  for (const auto& [name, value] : o.params) set_param(t.params, name, value);
  t.params.validate();
  t.backend = BackendFactory::resolve(o.backend);
  if (o.batch > 0) t.batch = o.batch;
  if (o.threads < 0) throw Error("threads must be >= 0");
  t.backend_options.threads = o.threads;
  return t;
}

pltrack::TrackRow internal_row(const TrackRow& r) {
  pltrack::TrackRow i;
  i.t = r.t_us;
  i.id = r.id;
  i.state = static_cast<pltrack::LineState>(r.state);
  i.x = r.x;
  i.y = r.y;
  i.theta = r.theta_rad;
  i.length = r.length_px;
  i.vx = r.vx_px_s;
  i.vy = r.vy_px_s;
  i.events = r.events;
  return i;
}

TrackRow public_row(const pltrack::TrackRow& i) {
  TrackRow r;
  r.t_us = i.t;
  r.id = i.id;
  r.state = static_cast<LineState>(i.state);
  r.x = i.x;
  r.y = i.y;
  r.theta_rad = i.theta;
  r.length_px = i.length;
  r.vx_px_s = i.vx;
  r.vy_px_s = i.vy;
  r.events = i.events;
  return r;
}

// Rows to the caller's callback, labels into a vector.
class Forward final : public TrackerObserver {
 public:
  Forward(bool labels, std::vector<Label>* out) : labels_(labels), out_(out) {}
  bool wants_labels() const override { return labels_; }
  void on_label(std::uint64_t, pltrack::Label l, std::int64_t) override { out_->push_back(static_cast<Label>(l)); }
  void on_track(const pltrack::TrackRow& row) override {
    if (callback) callback(public_row(row));
  }
  void on_check_done(Micros t) override {
    if (tick) tick(t);
  }
  RowCallback callback;
  std::function<void(std::int64_t)> tick;

 private:
  bool labels_;
  std::vector<Label>* out_;
};

Summary summary_of(const TrackFigures& f, const std::string& backend) {
  Summary s;
  s.backend = backend;
  s.events = f.events;
  s.passed_filter = f.passed_filter;
  s.lines_with_id = f.lines_with_id;
  s.mean_lifetime_s = f.mean_lifetime_s;
  s.median_lifetime_s = f.median_lifetime_s;
  s.track_rows = f.track_rows;
  s.json = f.summary_json;
  return s;
}

constexpr const char* kEventsInput = "events";

}  // namespace

std::string version() { return PLTRACK_VERSION; }

std::string track_csv_header() { return kTrackCsvHeader; }

std::string track_csv(const TrackRow& row) {
  std::string out;
  append_track_csv(out, internal_row(row));
  return out;
}

struct Tracker::Impl {
  Impl(Sensor s, const Options& o)
      : sensor{s.width, s.height},
        options(track_options(o)),
        forward(o.labels, &labels),
        validator(kEventsInput, sensor, false) {
    if (s.width < 1 || s.height < 1) throw Error("sensor width and height must be >= 1");
    options.input = kEventsInput;
    run = std::make_unique<TrackRun>(options, sensor, &forward);
  }
  SensorSize sensor;
  TrackOptions options;
  std::vector<Label> labels;
  Forward forward;
  io::EventValidator validator;
  std::unique_ptr<TrackRun> run;
  std::uint64_t pushed = 0;
  bool finished = false;

  // Checks every event first, on a copy of the validator: a bad one leaves
  // the tracker as it was (nothing of the call is tracked).
  template <class Get>
  void push(std::size_t n, Get&& get) {
    if (finished) throw Error("events: push after finish");
    io::EventValidator check = validator;
    EventBatch b;
    b.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Event e = get(i);
      const auto where = [&] { return "event " + std::to_string(pushed + i); };
      if (e.p > 1) check.fail(where(), "polarity " + std::to_string(e.p) + " (p must be 0 or 1)");
      check.accept(e.t, e.x, e.y, where);
      b.push_back(pltrack::Event{e.t, e.x, e.y, e.p});
    }
    validator = check;
    pushed += n;
    run->push(b);
  }
};

Tracker::Tracker(Sensor sensor, const Options& options) {
  translating([&] { impl_ = std::make_unique<Impl>(sensor, options); });
}
Tracker::~Tracker() = default;
Tracker::Tracker(Tracker&&) noexcept = default;
Tracker& Tracker::operator=(Tracker&&) noexcept = default;

void Tracker::on_track(RowCallback callback) { impl_->forward.callback = std::move(callback); }

void Tracker::on_tick(std::function<void(std::int64_t t_us)> callback) { impl_->forward.tick = std::move(callback); }

void Tracker::push(const Event* events, std::size_t n) {
  translating([&] { impl_->push(n, [&](std::size_t i) { return events[i]; }); });
}

void Tracker::push(const std::int64_t* t, const std::uint16_t* x, const std::uint16_t* y, const std::uint8_t* p,
                   std::size_t n) {
  translating([&] { impl_->push(n, [&](std::size_t i) { return Event{t[i], x[i], y[i], p[i]}; }); });
}

Summary Tracker::finish() {
  return translating([&] {
    if (impl_->finished) throw Error("events: finish called twice");
    impl_->finished = true;
    return summary_of(impl_->run->finish("events", impl_->validator.counts()), impl_->options.backend);
  });
}

const std::vector<Label>& Tracker::labels() const { return impl_->labels; }

std::vector<std::string> parameter_names() {
  std::vector<std::string> out;
  for (const ParamInfo& p : list_params(Params{})) out.push_back(p.name);
  return out;
}

struct Recording::Impl {
  std::unique_ptr<io::EventReader> reader;
  EventBatch batch;
};

Recording::Recording(const std::string& path, const std::string& topic) {
  translating([&] {
    io::ReaderOptions o;
    o.topic = topic;
    impl_ = std::make_unique<Impl>();
    impl_->reader = io::open_events(path, o);
  });
}
Recording::~Recording() = default;
Recording::Recording(Recording&&) noexcept = default;
Recording& Recording::operator=(Recording&&) noexcept = default;

bool Recording::next(std::vector<Event>& out, std::size_t max_events) {
  return translating([&] {
    out.clear();
    if (max_events == 0) throw Error("next: max_events must be >= 1");
    EventBatch& b = impl_->batch;
    const bool more = impl_->reader->next_batch(b, max_events);
    for (std::size_t i = 0; i < b.size(); ++i) out.push_back({b.t[i], b.x[i], b.y[i], b.p[i]});
    return more;
  });
}

Sensor Recording::sensor() const { return {impl_->reader->sensor().width, impl_->reader->sensor().height}; }

std::string Recording::format() const { return std::string(io::format_name(impl_->reader->format())); }

struct RosEventDecoder::Impl {
  Impl(const std::string& t, const std::string& n)
      : type(t),
        name(n),
        kind(io::rosbag::kind_of(t)),
        validator(n, SensorSize{}, false),
        messages(validator, [this](std::uint64_t off) { return where(off); }, std::nullopt) {
    if (kind == io::rosbag::Kind::None) throw Error(name + ": message type " + type + " holds no events pltrack reads");
  }
  std::string where(std::uint64_t off) const { return "message " + std::to_string(index) + ", byte " + std::to_string(off); }
  std::string type, name;
  io::rosbag::Kind kind;
  io::EventValidator validator;
  io::RosEventMessages messages;
  std::uint64_t index = 0;
  EventBatch batch;
};

RosEventDecoder::RosEventDecoder(const std::string& type, const std::string& name) {
  translating([&] { impl_ = std::make_unique<Impl>(type, name); });
}
RosEventDecoder::~RosEventDecoder() = default;
RosEventDecoder::RosEventDecoder(RosEventDecoder&&) noexcept = default;
RosEventDecoder& RosEventDecoder::operator=(RosEventDecoder&&) noexcept = default;

bool RosEventDecoder::supports(const std::string& type) { return io::rosbag::kind_of(type) != io::rosbag::Kind::None; }

void RosEventDecoder::decode(const std::uint8_t* data, std::size_t n, std::vector<Event>& out) {
  translating([&] {
    Impl& d = *impl_;
    d.messages.start(d.kind, d.type, d.name, data, 0, n);
    do {
      d.batch.clear();
      d.messages.drain(d.batch, std::size_t{1} << 16);
      for (std::size_t i = 0; i < d.batch.size(); ++i) out.push_back({d.batch.t[i], d.batch.x[i], d.batch.y[i], d.batch.p[i]});
    } while (!d.batch.empty() && !d.messages.done());
    ++d.index;
  });
}

bool RosEventDecoder::has_sensor() const { return impl_->messages.sensor_known(); }

Sensor RosEventDecoder::sensor() const { return {impl_->validator.sensor().width, impl_->validator.sensor().height}; }

Summary track_file(const std::string& path, const Options& options, const RowCallback& on_row, std::vector<Label>* labels) {
  return translating([&] {
    TrackOptions o = track_options(options);
    o.input = path;
    std::vector<Label> sink;
    Forward forward(labels != nullptr, labels != nullptr ? labels : &sink);
    forward.callback = on_row;
    return summary_of(run_track(o, &forward), o.backend);
  });
}

}  // namespace pltrack::api
