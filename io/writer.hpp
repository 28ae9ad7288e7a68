#pragma once

#include <memory>
#include <string>

#include "core/events.hpp"

namespace pltrack::io {

// Writes events to a file; nothing appears at the path until finish().
class EventWriter {
 public:
  virtual ~EventWriter() = default;
  virtual void write(const EventBatch& batch) = 0;
  // What was written so far goes out now (a live stream: `pltrack replay`);
  // only for outputs written in place (standard output, a pipe).
  virtual void flush() {}
  virtual void finish() = 0;
};

// Picks the format from the extension: ".txt" text, ".bin" the project's
// binary format, ".h5"/".hdf5" HDF5 in the DSEC layout. Throws std::runtime_error for any other extension.
std::unique_ptr<EventWriter> open_writer(const std::string& path, SensorSize sensor);

}  // namespace pltrack::io
