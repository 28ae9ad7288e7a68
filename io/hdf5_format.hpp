// HDF5 event files in the DSEC layout (".h5", ".hdf5"), through libhdf5's C API.
//
//   /events/t    uint32 (any integer type is read), microseconds after t_offset
//   /events/x    uint16
//   /events/y    uint16
//   /events/p    uint8, 0 = OFF, 1 = ON
//   /t_offset    int64 scalar, microseconds (optional when reading: 0)
//   /ms_to_idx   uint64, [m] = index of the first event with t >= m ms
//                (written; not needed for reading, which streams in order)
//   attributes width, height (int32) on the root group: pltrack's writer
//                stores the sensor there; DSEC files have none.
//
// Sensor size when reading: ReaderOptions::sensor, else the width/height
// attributes, else 640x480 (the DSEC event cameras).
// Compression: whatever filters this libhdf5 has (gzip/deflate, shuffle,
// ...). A filter it lacks (DSEC's Blosc, LZ4, ...) is named in the error.
// The writer writes chunked datasets, shuffle + gzip level 1.
#pragma once

#include <memory>
#include <string>

#include "io/reader.hpp"
#include "io/writer.hpp"

namespace pltrack::io {

// The 640x480 of DSEC's cameras, for files that do not say their size.
inline constexpr SensorSize kHdf5DefaultSensor{640, 480};
// The largest side whose coordinates fit events/x, events/y (uint16).
inline constexpr int kHdf5MaxSide = 65536;

// True if the 8-byte HDF5 signature is in `head` at byte 0, or at 512,
// 1024, 2048, ... (where the library puts it after a user block).
bool has_hdf5_signature(const std::string& head);

// Throws InputError naming the file when this build has no HDF5 support.
std::unique_ptr<EventReader> open_hdf5_reader(const std::string& path, const ReaderOptions& options);
// The HDF5 reader's checks over the records a helper process writes
// (io/hdf5_isolated.cpp), read from the file `records`: everything the
// tracker's process runs for an HDF5 file. For the hdf5pipe fuzz target.
std::unique_ptr<EventReader> open_hdf5_pipe_reader(const std::string& records, const ReaderOptions& options);
// Throws std::runtime_error when this build has no HDF5 support.
std::unique_ptr<EventWriter> open_hdf5_writer(const std::string& path, SensorSize sensor);

}  // namespace pltrack::io
