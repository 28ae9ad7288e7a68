// numpy <-> pltrack: event arrays in and out, track rows and labels out.
// Everything here runs with the GIL held; the heavy work (reading,
// tracking) fills these C++ containers without it.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/events.hpp"
#include "io/validator.hpp"
#include "tracker/tracker_core.hpp"

namespace pltrack::python {

namespace py = pybind11;

// One row of pltrack.read()'s array: dtype [t <i8, x <u2, y <u2, p i1], packed.
#pragma pack(push, 1)
struct EventRecord {
  std::int64_t t;
  std::uint16_t x;
  std::uint16_t y;
  std::int8_t p;
};
#pragma pack(pop)

// Owns the records; the array made from it keeps it alive (no copy).
py::array events_array(std::vector<EventRecord>&& records);

// Reads the fields t, x, y, p of `events` (a structured array, or anything
// indexable by those names holding integer arrays of one length) and checks
// every event with `validator` (inside the sensor, in time order, p 0 or 1).
// `index`: the position of the first event in the stream, for errors;
// advanced past these events. Throws io::InputError.
EventBatch events_batch(py::handle events, io::EventValidator& validator, std::uint64_t& index);

// Collects what a run reports, for the arrays below.
class Collector final : public TrackerObserver {
 public:
  explicit Collector(bool keep_labels) : keep_labels_(keep_labels) {}
  void on_label(std::uint64_t index, Label label, std::int64_t object) override;
  void on_track(const TrackRow& row) override { rows_.push_back(row); }

  // The rows since the last call, as the tracks array; forgets them.
  py::array take_tracks();
  // The labels since the last call, as the labels array; forgets them.
  py::array take_labels();

 private:
  bool keep_labels_;
  std::vector<TrackRow> rows_;
  std::vector<std::uint8_t> labels_;
  std::vector<std::int64_t> objects_;
};

}  // namespace pltrack::python
