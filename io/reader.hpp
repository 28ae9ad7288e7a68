// One interface for every event file format. Readers stream: they hold a
// bounded buffer, never the whole file, and hand out events in batches.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "core/batch_source.hpp"
#include "core/events.hpp"
#include "io/input_error.hpp"

namespace pltrack::io {

enum class Format { Text, Binary, Evt2, Evt3, Aedat4, Hdf5, Rosbag };

std::string_view format_name(Format f);

struct ReaderOptions {
  // An explicit sensor size (command line) overrides the file's header.
  std::optional<SensorSize> sensor;
  // Drop events outside the sensor, going backwards in time, or that the
  // decoder cannot complete (counted in ReadCounts) instead of stopping
  // with an error.
  bool drop_invalid = false;
  // ROS bags: the topic to read (empty: the first event topic).
  std::string topic;
  // EVT 2.0 / 3.0: time high words (EVT_TIME_HIGH: 64 us steps in EVT 2.0,
  // 4096 us in EVT 3.0) say how far the stream's time has come, also while
  // no events come (a still scene); with this set, a batch carries
  // that time (EventBatch::time_floor, also in a batch without events) and
  // the tracker runs the ticks up to it without waiting for the next event.
  // An event earlier than such a time is then "going backwards". Off by
  // default: trailing time words would add ticks at the end of a file.
  bool time_markers = false;
};

struct ReadCounts {
  std::uint64_t dropped_outside = 0;
  std::uint64_t dropped_backwards = 0;
  // EVT 2.0 / 3.0 events the decoder cannot complete: before the stream's
  // first time-high word, before the first row (EVT_ADDR_Y), or a vector
  // without its VECT_BASE_X (a recording cut mid-stream, or garbage).
  std::uint64_t dropped_incomplete = 0;
};

class EventReader : public BatchSource {
 public:
  // BatchSource::next_batch: throws InputError naming the file and position
  // on bad input.
  virtual SensorSize sensor() const = 0;
  virtual Format format() const = 0;
  virtual const ReadCounts& counts() const = 0;
};

// Looks at the first bytes of the file. Throws InputError for a missing,
// empty or unrecognised file.
Format detect_format(const std::string& path);

// Detects the format and opens the matching reader.
std::unique_ptr<EventReader> open_events(const std::string& path, const ReaderOptions& options = {});

}  // namespace pltrack::io
