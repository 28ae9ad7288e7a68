// The DSEC layout's four columns as libhdf5 decodes them, before any check
// on the events themselves (those are the reader's, io/hdf5_reader.cpp).
// Two sources give the same values and the same failures:
//   - libhdf5 in this process (io/hdf5_local.cpp);
//   - libhdf5 in a helper process, `pltrack-hdf5-reader`, whose output comes
//     through a pipe (io/hdf5_isolated.cpp). A malformed file that crashes
//     libhdf5 (docs/formats.md: it does, on object headers) then ends the
//     helper, not the tracker, and becomes an InputError naming the file.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/events.hpp"

namespace pltrack::io {

// A failure of the file, with the reader's position ("dataset events/x",
// "event 65536", "byte 0") and what is wrong; the reader turns it into an
// InputError naming the file.
struct Hdf5Failure {
  std::string where, what;
};

struct Hdf5Header {
  SensorSize stored{0, 0};  // the width / height attributes; 0x0 = none
  Micros t_offset = 0;
  std::uint64_t size = 0;   // events in the file
};

// t, x, y, p of up to kHdf5ChunkEvents events, in libhdf5's conversion to int64.
using Hdf5Chunk = std::array<std::vector<std::int64_t>, 4>;
inline constexpr std::size_t kHdf5ChunkEvents = 1 << 16;

class Hdf5Columns {
 public:
  virtual ~Hdf5Columns() = default;
  virtual const Hdf5Header& header() const = 0;
  // The next chunk of the columns (each column resized to its count);
  // false at the end. Throws Hdf5Failure.
  virtual bool next_chunk(Hdf5Chunk& chunk) = 0;
};

// libhdf5 in this process. Throws Hdf5Failure.
std::unique_ptr<Hdf5Columns> open_local_hdf5_columns(const std::string& path);
// libhdf5 in the helper executable `helper`, started for this file. Throws Hdf5Failure.
std::unique_ptr<Hdf5Columns> open_isolated_hdf5_columns(const std::string& path, const std::string& helper);

// The records a helper writes, read from the file `records` (no process):
// the parent's side of the pipe alone, for the hdf5pipe fuzz target and tests.
std::unique_ptr<Hdf5Columns> open_hdf5_pipe_columns(const std::string& records);

// The helper to use: $PLTRACK_HDF5_HELPER (a path; "in-process" for none),
// else pltrack-hdf5-reader beside this library or executable, or in
// libexec/pltrack/ of a folder above it (the build tree and the install
// tree both have it there); "" when there is none (then libhdf5 runs in
// this process).
std::string find_hdf5_helper();

// The source open_hdf5_reader uses: the helper where find_hdf5_helper() gives one.
std::unique_ptr<Hdf5Columns> open_hdf5_columns(const std::string& path);

// The helper's side of the pipe: writes what open_local_hdf5_columns reads
// from `path` to file descriptor `fd`, a failure included. Returns the
// helper's exit code.
int write_hdf5_columns(const std::string& path, int fd);

}  // namespace pltrack::io
