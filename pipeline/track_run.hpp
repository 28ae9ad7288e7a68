// One tracking run over a file: read -> track -> write outputs and summary.
// What `pltrack track` does, callable from C++ (tests, benchmarks).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "io/reader.hpp"
#include "tracker/backend.hpp"
#include "tracker/params.hpp"

namespace pltrack {

struct TrackOptions {
  std::string input;
  io::ReaderOptions reader;
  Params params;
  std::string backend = "reference";
  std::size_t batch = 1 << 16;  // max events per microbatch
  int threads = 0;              // tbb backend: worker threads (0: every hardware thread)
  int device = -1;              // OpenCL device index (-1: $PLTRACK_OPENCL_DEVICE, else the first GPU, else 0)
  std::string kernels_dir;      // OpenCL kernel sources to build (empty: $PLTRACK_KERNELS_DIR, else embedded)
  std::string tracks_path;      // empty: not written
  std::string labels_path;
  std::string summary_path;
};

struct TrackFigures {
  std::uint64_t events = 0;
  std::uint64_t passed_filter = 0;
  std::uint64_t lines_with_id = 0;
  double mean_lifetime_s = 0;
  double median_lifetime_s = 0;
  double wall_s = 0;
  double events_per_s = 0;
  std::uint64_t track_rows = 0;
  std::string summary_json;  // what --summary writes
  std::string backend_members;  // the backend's own summary members (JSON "k": v, ...), or empty
};

// The backend names of this build, comma-separated: "reference, tbb, opencl".
std::string available_backends();

// Builds a backend by name: "reference", or "tbb" / "opencl" where built in.
// Throws std::invalid_argument for an unknown name.
std::unique_ptr<Backend> make_backend(const std::string& name, SensorSize sensor, const Params& params,
                                      const TrackOptions& options);

TrackFigures run_track(const TrackOptions& options);

}  // namespace pltrack
