#include "python/arrays.hpp"

#include <initializer_list>
#include <utility>

namespace pltrack::python {
namespace {

py::module_ numpy() { return py::module_::import("numpy"); }

// A packed structured dtype from (name, numpy format) pairs.
py::dtype record_dtype(std::initializer_list<std::pair<const char*, const char*>> fields) {
  py::list list;
  for (const auto& [name, format] : fields) list.append(py::make_tuple(name, format));
  return numpy().attr("dtype")(list).cast<py::dtype>();
}

template <class T>
py::array column(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

// names[codes[i]] for every i, as a numpy string array (one vectorised take).
py::object names_column(const std::vector<std::uint8_t>& codes, const py::list& names) {
  return numpy().attr("array")(names).attr("take")(column(codes));
}

// One field of the caller's events as int64, with the reason if it is not usable.
py::array_t<std::int64_t> field(py::handle events, const char* name) {
  py::object col;
  try {
    col = events[name];
  } catch (const py::error_already_set&) {
    throw py::type_error(std::string("events: no field \"") + name +
                         "\" (expected a structured array or mapping with t, x, y, p)");
  }
  const py::array a = py::array::ensure(col);
  if (!a || a.ndim() != 1) throw py::type_error(std::string("events: field ") + name + " is not a 1-D array");
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u' && kind != 'b') {
    throw py::type_error(std::string("events: field ") + name + " must hold integers (t in microseconds)");
  }
  return py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
}

}  // namespace

py::array events_array(std::vector<EventRecord>&& records) {
  auto* owned = new std::vector<EventRecord>(std::move(records));
  const py::capsule free(owned, [](void* p) { delete static_cast<std::vector<EventRecord>*>(p); });
  const py::dtype dtype = record_dtype({{"t", "<i8"}, {"x", "<u2"}, {"y", "<u2"}, {"p", "i1"}});
  static_assert(sizeof(EventRecord) == 13, "the dtype above is packed");
  return py::array(dtype, {static_cast<py::ssize_t>(owned->size())}, {static_cast<py::ssize_t>(sizeof(EventRecord))},
                   owned->data(), free);
}

EventBatch events_batch(py::handle events, io::EventValidator& validator, std::uint64_t& index) {
  const auto t = field(events, "t"), x = field(events, "x"), y = field(events, "y"), p = field(events, "p");
  const py::ssize_t n = t.shape(0);
  if (x.shape(0) != n || y.shape(0) != n || p.shape(0) != n) throw py::value_error("events: t, x, y, p differ in length");
  const auto tv = t.unchecked<1>(), xv = x.unchecked<1>(), yv = y.unchecked<1>(), pv = p.unchecked<1>();
  EventBatch b;
  b.reserve(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto where = [&] { return "event " + std::to_string(index + static_cast<std::uint64_t>(i)); };
    if (pv(i) != 0 && pv(i) != 1) validator.fail(where(), "polarity " + std::to_string(pv(i)) + " (p must be 0 or 1)");
    if (validator.accept(tv(i), xv(i), yv(i), where)) {
      b.push_back(Event{tv(i), static_cast<std::uint16_t>(xv(i)), static_cast<std::uint16_t>(yv(i)),
                        static_cast<std::uint8_t>(pv(i))});
    }
  }
  index += static_cast<std::uint64_t>(n);
  return b;
}

void Collector::on_label(std::uint64_t, Label label, std::int64_t object) {
  if (!keep_labels_) return;
  labels_.push_back(static_cast<std::uint8_t>(label));
  objects_.push_back(object);
}

py::array Collector::take_tracks() {
  const std::size_t n = rows_.size();
  std::vector<std::int64_t> t(n), id(n);
  std::vector<std::uint8_t> state(n);
  std::vector<double> x(n), y(n), theta(n), length(n), vx(n), vy(n);
  std::vector<std::uint64_t> events(n);
  for (std::size_t i = 0; i < n; ++i) {
    const TrackRow& r = rows_[i];
    t[i] = r.t, id[i] = r.id, state[i] = static_cast<std::uint8_t>(r.state);
    x[i] = r.x, y[i] = r.y, theta[i] = r.theta, length[i] = r.length, vx[i] = r.vx, vy[i] = r.vy, events[i] = r.events;
  }
  rows_.clear();
  // The columns of the tracks CSV (pipeline/recorder.hpp), same names.
  const py::dtype dtype = record_dtype({{"t_us", "<i8"}, {"id", "<i8"}, {"state", "<U12"}, {"x", "<f8"}, {"y", "<f8"},
                                        {"theta_rad", "<f8"}, {"length_px", "<f8"}, {"vx_px_s", "<f8"},
                                        {"vy_px_s", "<f8"}, {"events", "<u8"}});
  py::array out = numpy().attr("empty")(n, dtype);
  py::list names;
  for (int s = 0; s < 3; ++s) names.append(state_name(static_cast<LineState>(s)));
  out["t_us"] = column(t);
  out["id"] = column(id);
  out["state"] = names_column(state, names);
  out["x"] = column(x);
  out["y"] = column(y);
  out["theta_rad"] = column(theta);
  out["length_px"] = column(length);
  out["vx_px_s"] = column(vx);
  out["vy_px_s"] = column(vy);
  out["events"] = column(events);
  return out;
}

py::array Collector::take_labels() {
  const py::dtype dtype = record_dtype({{"label", "<U10"}, {"object", "<i8"}});
  py::array out = numpy().attr("empty")(labels_.size(), dtype);
  py::list names;
  for (int l = 0; l < 5; ++l) names.append(label_name(static_cast<Label>(l)));
  out["label"] = names_column(labels_, names);
  out["object"] = column(objects_);
  labels_.clear();
  objects_.clear();
  return out;
}

}  // namespace pltrack::python
