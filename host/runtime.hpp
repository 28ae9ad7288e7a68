// OpenCL device selection and program build, shared by every backend
// instance that runs on the same device (one build per process; optionally a
// per-device binary cache on disk).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "host/cl.hpp"

namespace pltrack::opencl {

// Devices are numbered across platforms in the order the ICD loader reports
// them (platform order, then device order): what --device N selects.
struct DeviceEntry {
  int index = 0;
  int platform_index = 0;
  cl::Platform platform;
  cl::Device device;
};

std::vector<DeviceEntry> enumerate_devices();

// A human-readable list of platforms and devices (pltrack devices); marks the
// device that the default selection would pick.
std::string describe_devices();

struct RuntimeOptions {
  int device = -1;          // -1: $PLTRACK_OPENCL_DEVICE, else the first GPU, else device 0
  std::string kernels_dir;  // empty: $PLTRACK_KERNELS_DIR, else the sources embedded at build time
  bool disk_cache = true;   // per-device program binary cache ($PLTRACK_KERNEL_CACHE=0 turns it off)
};

// One kernel source file (name as in kernels/, text).
struct KernelSource {
  std::string name;
  std::string text;
};

// The kernel sources in build order (shared_types.h first): from `dir`
// when it is not empty, else the embedded copies.
std::vector<KernelSource> kernel_sources(const std::string& dir);

class Runtime {
 public:
  // Throws std::runtime_error when no OpenCL device is found, the index is
  // out of range, or the program does not build (with the build log).
  explicit Runtime(const RuntimeOptions& options = {});

  const cl::Context& context() const { return context_; }
  const cl::Device& device() const { return device_; }
  const cl::Program& program() const { return program_; }
  int device_index() const { return index_; }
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
  std::string device_name_;
  std::string sources_origin_;
  std::string cache_status_;
  double build_s_ = 0;
};

// Creates a runtime (convenience for the pipeline: one per tracking run).
std::shared_ptr<const Runtime> make_runtime(const RuntimeOptions& options);

}  // namespace pltrack::opencl
