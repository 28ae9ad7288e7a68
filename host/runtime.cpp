#include "host/runtime.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "host/program_cache.hpp"

namespace pltrack::opencl {
namespace {

const char* kBuildOptions = "-cl-std=CL1.2";

std::string env_or_empty(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

}  // namespace

ResolvedRuntimeOptions resolve_runtime_options(const RuntimeOptions& options) {
  ResolvedRuntimeOptions r;
  r.device = options.device;
  if (r.device < 0) {
    if (const std::string env = env_or_empty("PLTRACK_OPENCL_DEVICE"); !env.empty()) {
      char* end = nullptr;
      const long v = std::strtol(env.c_str(), &end, 10);
      if (*end != '\0' || v < 0) throw std::runtime_error("PLTRACK_OPENCL_DEVICE=\"" + env + "\" is not a device index");
      r.device = static_cast<int>(v);
      r.device_origin = "PLTRACK_OPENCL_DEVICE";
    }
  }
  r.kernels_dir = options.kernels_dir.empty() ? env_or_empty("PLTRACK_KERNELS_DIR") : options.kernels_dir;
  r.disk_cache = options.disk_cache && env_or_empty("PLTRACK_KERNEL_CACHE") != "0";
  if (const std::string xdg = env_or_empty("XDG_CACHE_HOME"); !xdg.empty()) {
    r.cache_dir = (std::filesystem::path(xdg) / "pltrack").string();
  } else if (const std::string home = env_or_empty("HOME"); !home.empty()) {
    r.cache_dir = (std::filesystem::path(home) / ".cache" / "pltrack").string();
  }
  return r;
}

namespace {

// A sub-device is never released. With PoCL 3.1 (Debian 12) the pthread
// device's worker threads still reach a released sub-device when they take
// the next commands, of any context: the process crashed in
// POclReleaseEvent on a worker thread in 2 to 9 runs of 40 of
// OpenClIdentity.EveryComputeUnitCountGivesTheReferenceBytes on a loaded
// 2-core machine, right after the test's sub-device runtime was destroyed
// (in 0 of 60 with the sub-devices kept; finishing the queues before the
// release did not help). So each one
// keeps an extra reference here for the life of the process: a few hundred
// bytes per Runtime made with compute_units. The list is never destroyed,
// so nothing is released at exit either, and it stays reachable (no leak
// report under LeakSanitizer).
void keep_for_process(const cl::Device& sub) {
  static std::mutex m;
  static auto* const kept = new std::vector<cl_device_id>();
  const std::lock_guard<std::mutex> lock(m);
  if (clRetainDevice(sub()) == CL_SUCCESS) kept->push_back(sub());
}

}  // namespace

cl::Device partition_device(const cl::Device& device, int compute_units) {
  const cl_uint units = device.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>();
  if (compute_units < 1 || static_cast<cl_uint>(compute_units) > units) {
    throw std::runtime_error("--opencl-compute-units " + std::to_string(compute_units) + ": the device has " +
                             std::to_string(units) + " compute units");
  }
  if (static_cast<cl_uint>(compute_units) == units) return device;
  const std::vector<cl_device_partition_property> types = device.getInfo<CL_DEVICE_PARTITION_PROPERTIES>();
  const auto supports = [&](cl_device_partition_property t) {
    return std::find(types.begin(), types.end(), t) != types.end();
  };
  std::vector<cl_device_partition_property> props;
  if (supports(CL_DEVICE_PARTITION_BY_COUNTS)) {
    props = {CL_DEVICE_PARTITION_BY_COUNTS, static_cast<cl_device_partition_property>(compute_units),
             CL_DEVICE_PARTITION_BY_COUNTS_LIST_END, 0};
  } else if (supports(CL_DEVICE_PARTITION_EQUALLY)) {
    props = {CL_DEVICE_PARTITION_EQUALLY, static_cast<cl_device_partition_property>(compute_units), 0};
  } else {
    throw std::runtime_error("--opencl-compute-units " + std::to_string(compute_units) +
                             ": the device cannot be partitioned (it has " + std::to_string(units) +
                             " compute units)");
  }
  std::vector<cl::Device> subs;
  try {
    cl::Device parent = device;
    parent.createSubDevices(props.data(), &subs);
  } catch (const cl::Error& e) {
    throw std::runtime_error(describe(e, "a sub-device of " + std::to_string(compute_units) + " compute units"));
  }
  if (subs.empty()) throw std::runtime_error("OpenCL: no sub-device of " + std::to_string(compute_units) + " compute units");
  for (const cl::Device& d : subs) keep_for_process(d);
  return subs.front();
}

Runtime::Runtime(const RuntimeOptions& options) {
  const ResolvedRuntimeOptions o = resolve_runtime_options(options);
  const std::vector<DeviceEntry> devices = enumerate_devices();
  index_ = select_device(o.device, o.device_origin, devices);
  const DeviceEntry& entry = devices[static_cast<std::size_t>(index_)];
  device_ = entry.device;
  sources_origin_ = o.kernels_dir.empty() ? "embedded" : o.kernels_dir;
  const std::string text = program_text(kernel_sources(o.kernels_dir));
  try {
    device_name_ = trim_info(device_.getInfo<CL_DEVICE_NAME>());
    if (options.compute_units > 0) device_ = partition_device(device_, options.compute_units);
    compute_units_ = static_cast<int>(device_.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>());
    context_ = cl::Context(device_);
  } catch (const cl::Error& e) {
    throw std::runtime_error(describe(e, "OpenCL device " + std::to_string(index_)));
  }

  const auto start = std::chrono::steady_clock::now();
  const ProgramCache cache(o.disk_cache ? o.cache_dir : std::string());
  const std::filesystem::path cache_file = cache.file_for(entry.platform, device_, kBuildOptions, text);
  if (!o.disk_cache) {
    cache_status_ = "off";
  } else if (!cache.available()) {
    cache_status_ = "unavailable";
  } else if (auto cached = cache.load(context_, device_, cache_file, kBuildOptions)) {
    program_ = *cached;
    cache_status_ = "hit";
  } else {
    cache_status_ = "miss";
  }
  if (cache_status_ != "hit") {
    cl::Program p;
    try {
      p = cl::Program(context_, text);
      p.build({device_}, kBuildOptions);
    } catch (const cl::Error& e) {
      std::string log;
      try {
        log = p.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device_);
      } catch (const cl::Error&) {
      }
      throw std::runtime_error(describe(e, "building the OpenCL kernels (" + sources_origin_ + ") for " + device_name_) +
                               "\nbuild log:\n" + log);
    }
    program_ = p;
    cache.store(program_, cache_file);
  }
  build_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::shared_ptr<const Runtime> make_runtime(const RuntimeOptions& options) { return std::make_shared<Runtime>(options); }

}  // namespace pltrack::opencl
