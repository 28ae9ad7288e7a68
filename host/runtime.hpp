// The OpenCL device, context and built program, shared by every backend
// instance that runs on the same device (one build per process; a per-device
// binary cache on disk, host/program_cache.hpp). Device listing and
// selection: host/device_list.hpp; kernel sources: host/kernel_sources.hpp.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "host/cl.hpp"
#include "host/device_list.hpp"
#include "host/kernel_sources.hpp"

namespace pltrack::opencl {

struct RuntimeOptions {
  int device = -1;          // -1: $PLTRACK_OPENCL_DEVICE, else the first GPU, else device 0
  std::string kernels_dir;  // empty: $PLTRACK_KERNELS_DIR, else the sources embedded at build time
  bool disk_cache = true;   // per-device program binary cache ($PLTRACK_KERNEL_CACHE=0 turns it off)
  // Compute units to run the kernels on: N > 0 makes a sub-device of N
  // compute units (clCreateSubDevices, by counts or equally) and runs
  // everything there; N = the device's count, the whole device. 0: the
  // default for the device (kDefaultComputeUnits: the whole device).
  int compute_units = 0;
};

// RuntimeOptions completed from the environment, which is read here and
// nowhere else: PLTRACK_OPENCL_DEVICE (when device is -1),
// PLTRACK_KERNELS_DIR (when kernels_dir is empty), PLTRACK_KERNEL_CACHE=0
// (cache off), XDG_CACHE_HOME or HOME (where the cache lives).
struct ResolvedRuntimeOptions {
  int device = -1;
  std::string device_origin = "--device";  // where the index came from, for error messages
  std::string kernels_dir;
  bool disk_cache = true;
  std::string cache_dir;  // empty: no place for a cache
};
ResolvedRuntimeOptions resolve_runtime_options(const RuntimeOptions& options);

class Runtime {
 public:
  // Throws std::runtime_error when no OpenCL device is found, the index is
  // out of range, or the program does not build (with the build log).
  explicit Runtime(const RuntimeOptions& options = {});

  const cl::Context& context() const { return context_; }
  const cl::Device& device() const { return device_; }
  const cl::Program& program() const { return program_; }
  int device_index() const { return index_; }
  int compute_units() const { return compute_units_; }  // of device(): a sub-device's, or the whole device's
  const std::string& device_name() const { return device_name_; }
  const std::string& sources_origin() const { return sources_origin_; }  // "embedded" or the directory
  // "hit", "miss" (built and stored), "off" or "unavailable".
  const std::string& cache_status() const { return cache_status_; }
  double build_seconds() const { return build_s_; }

 private:
  cl::Context context_;
  cl::Device device_;
  cl::Program program_;
  int index_ = -1;
  int compute_units_ = 0;
  std::string device_name_;
  std::string sources_origin_;
  std::string cache_status_;
  double build_s_ = 0;
};

// The sub-device of `compute_units` compute units of `device` (the device
// itself when that is all of them). Throws std::runtime_error when the count
// is out of range or the device cannot be partitioned so.
cl::Device partition_device(const cl::Device& device, int compute_units);

// Creates a runtime (convenience for the pipeline: one per tracking run).
std::shared_ptr<const Runtime> make_runtime(const RuntimeOptions& options);

}  // namespace pltrack::opencl
