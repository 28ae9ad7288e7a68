// The pltrack Python module: read / info / track over files or numpy
// events, and a streaming Tracker. It drives the same C++ run as the CLI
// (pipeline/track_run.hpp), so tracks, labels and summaries are the CLI's.
// The GIL is released while files are read and while the tracker runs.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/batching.hpp"
#include "io/file.hpp"
#include "io/info.hpp"
#include "io/reader.hpp"
#include "io/sensor.hpp"
#include "pipeline/batch.hpp"
#include "pipeline/params_json.hpp"
#include "pipeline/track_run.hpp"
#include "python/arrays.hpp"

namespace pltrack::python {
namespace {

// The name numpy events go by in errors and in the summary's "input".
constexpr const char* kArrayInput = "events";
constexpr const char* kArrayFormat = "numpy";

py::object json_loads(const std::string& json) { return py::module_::import("json").attr("loads")(json); }
std::string json_dumps(py::handle obj) { return py::module_::import("json").attr("dumps")(obj).cast<std::string>(); }

// None, (width, height) or a name/"WxH" string as `--sensor` takes.
std::optional<SensorSize> to_sensor(py::handle sensor) {
  if (sensor.is_none()) return std::nullopt;
  if (py::isinstance<py::str>(sensor)) {
    const std::string text = sensor.cast<std::string>();
    if (auto s = io::parse_sensor(text)) return s;
    throw py::value_error("bad sensor \"" + text + "\": " + io::sensor_names_help());
  }
  const auto wh = sensor.cast<std::pair<int, int>>();
  if (wh.first < 1 || wh.second < 1) throw py::value_error("sensor width and height must be >= 1");
  return SensorSize{wh.first, wh.second};
}

io::ReaderOptions reader_options(py::handle sensor, bool drop_invalid) {
  io::ReaderOptions o;
  o.sensor = to_sensor(sensor);
  o.drop_invalid = drop_invalid;
  return o;
}

// params: None, a dict {name: value}, or the path of a parameter file (as
// `--params`); then the keyword overrides (as `--set`).
// preset= (as --preset: the starting point), then params (a dict or a
// parameter file), then the other keywords, as the CLI's --params and --set.
Params to_params(py::handle params, const py::kwargs& keywords) {
  Params p = preset_params(kDefaultPreset);
  py::dict overrides;
  std::optional<std::string> preset;
  for (const auto& [key, value] : keywords) {
    if (key.cast<std::string>() != "preset") {
      overrides[key] = value;
      continue;
    }
    try {
      preset = value.cast<std::string>();
      p = preset_params(*preset);
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    } catch (const py::cast_error&) {
      std::string names;
      for (const std::string& n : preset_names()) names += (names.empty() ? "" : ", ") + n;
      throw py::value_error("preset: expected a name (" + names + ")");
    }
  }
  if (py::isinstance<py::str>(params)) {
    const std::string path = params.cast<std::string>();
    std::ifstream in(path);
    if (!in) throw py::value_error("cannot read parameter file " + path);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    p = params_from(preset ? preset->c_str() : nullptr, &text, path);  // a summary without preset=: from the spec
  } else if (!params.is_none()) {
    apply_params_json(p, json_dumps(params), "params");
  }
  if (overrides.size() > 0) apply_params_json(p, json_dumps(overrides), "keyword arguments");
  p.validate();
  return p;
}

TrackOptions track_options(const std::string& backend, py::handle params, std::optional<std::size_t> batch,
                           const py::kwargs& overrides) {
  TrackOptions o;
  o.params = to_params(params, overrides);
  o.backend = backend;
  if (batch) {
    if (*batch < 1) throw py::value_error("batch must be >= 1");
    o.batch = *batch;
  }
  return o;
}

struct TrackResult {
  py::array tracks;
  py::array labels;
  py::object summary;
};

TrackResult make_result(Collector& c, const TrackFigures& f) {
  return TrackResult{c.take_tracks(), c.take_labels(), json_loads(f.summary_json)};
}

py::array read_events(const std::string& path, py::handle sensor, bool drop_invalid) {
  const io::ReaderOptions o = reader_options(sensor, drop_invalid);
  std::vector<EventRecord> records;
  {
    py::gil_scoped_release release;
    auto reader = io::open_events(path, o);
    EventBatch b;
    while (reader->next_batch(b, kDefaultReadChunk)) {
      for (std::size_t i = 0; i < b.size(); ++i) {
        records.push_back(EventRecord{b.t[i], b.x[i], b.y[i], static_cast<std::int8_t>(b.p[i])});
      }
    }
  }
  return events_array(std::move(records));
}

py::object read_info(const std::string& path, py::handle sensor, bool drop_invalid) {
  const io::ReaderOptions o = reader_options(sensor, drop_invalid);
  std::string json;
  {
    py::gil_scoped_release release;
    json = io::info_json(path, o);
  }
  return json_loads(json);
}

TrackResult track_events(py::handle source, py::handle sensor, const std::string& backend, py::handle params,
                  std::optional<std::size_t> batch, bool labels, bool drop_invalid, const py::kwargs& overrides) {
  TrackOptions o = track_options(backend, params, batch, overrides);
  Collector collector(labels);
  if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    o.input = py::module_::import("os").attr("fspath")(source).cast<std::string>();
    o.reader = reader_options(sensor, drop_invalid);
    TrackFigures f;
    {
      py::gil_scoped_release release;
      f = run_track(o, &collector);
    }
    return make_result(collector, f);
  }
  o.input = kArrayInput;
  const SensorSize s = to_sensor(sensor).value_or(SensorSize{});
  io::EventValidator validator(kArrayInput, s, drop_invalid);
  std::uint64_t index = 0;
  const EventBatch events = events_batch(source, validator, index);
  TrackFigures f;
  {
    py::gil_scoped_release release;
    TrackRun run(o, s, &collector);
    run.push(events);
    f = run.finish(kArrayFormat, validator.counts());
  }
  return make_result(collector, f);
}

// pltrack.Tracker: events pushed in pieces, the rows they produced back.
class StreamTracker {
 public:
  StreamTracker(py::handle sensor, const std::string& backend, py::handle params, std::optional<std::size_t> batch,
                bool labels, bool drop_invalid, const py::kwargs& overrides)
      : options_(track_options(backend, params, batch, overrides)),
        sensor_(to_sensor(sensor).value_or(SensorSize{})),
        validator_(kArrayInput, sensor_, drop_invalid),
        collector_(labels) {
    options_.input = kArrayInput;
    py::gil_scoped_release release;
    run_ = std::make_unique<TrackRun>(options_, sensor_, &collector_);
  }

  // Every event is checked before any is tracked, on a copy of the
  // validator: a bad event raises and leaves the tracker as it was (the
  // drop counts of drop_invalid too).
  py::array push(py::handle events) {
    Busy busy(*this);
    io::EventValidator check = validator_;
    std::uint64_t index = pushed_;
    const EventBatch b = events_batch(events, check, index);
    validator_ = check;
    pushed_ = index;
    {
      py::gil_scoped_release release;
      run_->push(b);
    }
    return collector_.take_tracks();
  }

  TrackResult finish() {
    Busy busy(*this);
    TrackFigures f;
    {
      py::gil_scoped_release release;
      f = run_->finish(kArrayFormat, validator_.counts());
    }
    finished_ = true;
    return make_result(collector_, f);
  }

  SensorSize sensor() const { return sensor_; }

 private:
  // Another Python thread may call in while the GIL is released: refuse
  // rather than race (checked and set with the GIL held).
  class Busy {
   public:
    explicit Busy(StreamTracker& t) : t_(t) {
      if (t_.finished_) throw py::value_error("Tracker.finish() was already called");
      if (t_.busy_) throw std::runtime_error("Tracker is in use by another thread");
      t_.busy_ = true;
    }
    ~Busy() { t_.busy_ = false; }
    Busy(const Busy&) = delete;
    Busy& operator=(const Busy&) = delete;

   private:
    StreamTracker& t_;
  };

  TrackOptions options_;
  SensorSize sensor_;
  io::EventValidator validator_;
  Collector collector_;
  std::unique_ptr<TrackRun> run_;
  std::uint64_t pushed_ = 0;
  bool busy_ = false;
  bool finished_ = false;
};

py::dict row_dict(const BatchRow& r) {
  py::dict d;
  d["file"] = r.file;
  d["format"] = r.format;
  d["events"] = r.events;
  d["duration_s"] = r.duration_s;
  d["lines_with_id"] = r.lines_with_id;
  d["mean_lifetime_s"] = r.mean_lifetime_s;
  d["events_per_s"] = r.events_per_s;
  d["status"] = r.status;
  d["error"] = r.error;
  return d;
}

BatchRow dict_row(const py::dict& d) {
  BatchRow r;
  r.file = d["file"].cast<std::string>();
  r.format = d["format"].cast<std::string>();
  r.events = d["events"].cast<std::uint64_t>();
  r.duration_s = d["duration_s"].cast<double>();
  r.lines_with_id = d["lines_with_id"].cast<std::uint64_t>();
  r.mean_lifetime_s = d["mean_lifetime_s"].cast<double>();
  r.events_per_s = d["events_per_s"].cast<double>();
  r.status = d["status"].cast<std::string>();
  r.error = d["error"].cast<std::string>();
  return r;
}

// The batch's pieces for pltrack.dask (python/pltrack/dask.py): the same
// inputs, outputs, rows and summary.csv as `pltrack batch`.
void add_batch_functions(py::module_& m) {
  m.def("_batch_inputs", [](const std::vector<std::string>& args) {
    std::vector<std::pair<std::string, std::string>> out;
    try {
      for (const BatchItem& i : batch_inputs(args)) out.emplace_back(i.input, i.name);
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
    return out;
  });
  m.def("_batch_outputs", [](const std::string& out_dir, const std::string& name, bool labels) {
    const BatchOutputs o = batch_outputs(out_dir, BatchItem{"", name}, labels);
    return py::make_tuple(o.tracks, o.labels, o.summary);
  });
  m.def(
      "_track_to_outputs",
      [](const std::string& input, const std::string& name, const std::string& out_dir, bool labels,
         const std::string& backend, py::handle params, const py::kwargs& overrides) {
        const TrackOptions o = track_options(backend, params, std::nullopt, overrides);
        BatchRow row;
        {
          py::gil_scoped_release release;
          row = track_to_outputs(BatchItem{input, name}, batch_outputs(out_dir, BatchItem{input, name}, labels), o);
        }
        return row_dict(row);
      },
      py::arg("input"), py::arg("name"), py::arg("out_dir"), py::arg("labels") = false, py::arg("backend") = "reference",
      py::arg("params") = py::none());
  m.def("_read_batch_csv", [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    py::list rows;
    for (const BatchRow& r : parse_batch_csv(ss.str())) rows.append(row_dict(r));
    return rows;
  });
  m.def("_write_batch_csv", [](const std::string& path, const py::list& rows) {
    std::string csv = kBatchCsvHeader;
    for (const py::handle r : rows) csv += batch_csv_row(dict_row(r.cast<py::dict>()));
    io::write_file_atomic(path, csv);
  });
}

}  // namespace
}  // namespace pltrack::python

PYBIND11_MODULE(_pltrack, m) {
  namespace py = pybind11;
  using namespace pltrack::python;
  m.doc() = "pltrack: line tracking in event-camera streams (C++ core; see README.md)";
  py::register_exception<pltrack::io::InputError>(m, "InputError", PyExc_ValueError);

  py::class_<TrackResult>(m, "TrackResult", "What a tracking run produced")
      .def_readonly("tracks", &TrackResult::tracks, "structured array, the columns of the tracks CSV")
      .def_readonly("labels", &TrackResult::labels, "structured array (label, object), one row per event")
      .def_readonly("summary", &TrackResult::summary, "dict, the summary JSON of `pltrack track --summary`")
      .def("__repr__", [](const TrackResult& r) {
        return "<pltrack.TrackResult: " + std::to_string(py::len(r.tracks)) + " track rows, " +
               std::to_string(py::len(r.labels)) + " labels>";
      });

  m.def("read", &read_events, py::arg("path"), py::arg("sensor") = py::none(), py::arg("drop_invalid") = false,
        "Reads an event file (any format pltrack reads) into a structured array t (int64 us), x, y (uint16), p (int8).");
  m.def("info", &read_info, py::arg("path"), py::arg("sensor") = py::none(), py::arg("drop_invalid") = false,
        "The figures of an event file, as `pltrack info` prints them (dict).");
  m.def("track", &track_events, py::arg("source"), py::kw_only(), py::arg("sensor") = py::none(),
        py::arg("backend") = "auto", py::arg("params") = py::none(), py::arg("batch") = py::none(),
        py::arg("labels") = true, py::arg("drop_invalid") = false,
        "Tracks lines in an event file (path) or an events array; keyword overrides set parameters by name.");

  py::class_<StreamTracker>(m, "Tracker", "Streaming tracker: push(events) returns the new track rows")
      .def(py::init<py::handle, const std::string&, py::handle, std::optional<std::size_t>, bool, bool, const py::kwargs&>(),
           py::kw_only(), py::arg("sensor") = py::none(), py::arg("backend") = "auto",
           py::arg("params") = py::none(), py::arg("batch") = py::none(), py::arg("labels") = false,
           py::arg("drop_invalid") = false)
      .def("push", &StreamTracker::push, py::arg("events"),
           "Tracks these events (after all earlier ones); returns the track rows they produced.")
      .def("finish", &StreamTracker::finish,
           "Ends the stream: a TrackResult with the last track rows, every label (labels=True) and the summary.")
      .def_property_readonly("sensor", [](const StreamTracker& t) { return py::make_tuple(t.sensor().width, t.sensor().height); });
  add_batch_functions(m);
}
