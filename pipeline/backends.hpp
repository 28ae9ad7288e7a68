// The one place that builds backends by name, for the CLI, the tests and the
// benchmarks alike. A factory keeps what is costly to set up (the OpenCL
// runtime: platform, context, compiled kernels) for every backend it makes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/events.hpp"
#include "tracker/backend.hpp"
#include "tracker/params.hpp"

namespace pltrack {

namespace opencl {
class RuntimeStart;
}

struct BackendOptions {
  int threads = 0;          // tbb backend: worker threads (0: every hardware thread)
  std::string tbb_design = "medium";  // tbb backend: coarse, medium or fine (TbbOptions::design)
  // tbb backend: solo (the reference's work on the calling thread) while
  // other work holds the cores (ContentionGuard); false: always parallel.
  bool tbb_guard = true;
  int device = -1;          // OpenCL device index (-1: $PLTRACK_OPENCL_DEVICE, else the first GPU, else 0)
  std::string kernels_dir;  // OpenCL kernel sources to build (empty: $PLTRACK_KERNELS_DIR, else embedded)
  // OpenCL: microbatches with fewer filtered events are matched on the host
  // (-1: the device's default, docs/opencl.md; 0: every one by the kernel).
  long long opencl_match_min = -1;
  std::size_t opencl_filter_piece = 0;  // OpenCL: events per filter launch (0: the default)
  int opencl_compute_units = 0;         // OpenCL: a sub-device of N compute units (0: the device's default)
  int opencl_filter_kernels = -1;       // OpenCL: 0 per event, 1 per tile, 2 serial (-1: the device's default)
  // OpenCL: the runtime comes up on another thread while the first batches
  // are tracked on the host (the same bytes); false: make() waits for it.
  bool opencl_async_start = true;
  // OpenCL: input batches decoded ahead on a thread of their own while this
  // one tracks (OpenClOptions::read_ahead; 0: read on the tracking thread).
  int opencl_read_ahead = -1;  // -1: the default
};

class BackendFactory {
 public:
  explicit BackendFactory(BackendOptions options = {});
  ~BackendFactory();

  // Throws std::invalid_argument for an unknown name, std::runtime_error if
  // the backend cannot start (no OpenCL device, kernels that do not build).
  std::unique_ptr<Backend> make(const std::string& name, SensorSize sensor, const Params& params);

  // The names this build knows, in the order `--help` lists them ("auto"
  // first: it names one of the others).
  static std::vector<std::string> available();
  // The backend "auto" stands for on this machine: opencl where a GPU is
  // (or PLTRACK_OPENCL_DEVICE names a device), tbb with 2 or more hardware
  // threads, else reference. Outputs are the same whichever runs: this is
  // only a speed choice. Any other name is returned as it is.
  static std::string resolve(const std::string& name);

 private:
  BackendOptions options_;
  std::shared_ptr<opencl::RuntimeStart> opencl_start_;  // shared by the opencl backends it makes
};

}  // namespace pltrack
