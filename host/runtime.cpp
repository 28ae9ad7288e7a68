#include "host/runtime.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "host/embedded_kernels.hpp"

namespace pltrack::opencl {

std::string status_name(cl_int status) {
  const char* name = nullptr;
  switch (status) {
    case CL_SUCCESS: name = "CL_SUCCESS"; break;
    case CL_DEVICE_NOT_FOUND: name = "CL_DEVICE_NOT_FOUND"; break;
    case CL_DEVICE_NOT_AVAILABLE: name = "CL_DEVICE_NOT_AVAILABLE"; break;
    case CL_COMPILER_NOT_AVAILABLE: name = "CL_COMPILER_NOT_AVAILABLE"; break;
    case CL_MEM_OBJECT_ALLOCATION_FAILURE: name = "CL_MEM_OBJECT_ALLOCATION_FAILURE"; break;
    case CL_OUT_OF_RESOURCES: name = "CL_OUT_OF_RESOURCES"; break;
    case CL_OUT_OF_HOST_MEMORY: name = "CL_OUT_OF_HOST_MEMORY"; break;
    case CL_PROFILING_INFO_NOT_AVAILABLE: name = "CL_PROFILING_INFO_NOT_AVAILABLE"; break;
    case CL_BUILD_PROGRAM_FAILURE: name = "CL_BUILD_PROGRAM_FAILURE"; break;
    case CL_INVALID_VALUE: name = "CL_INVALID_VALUE"; break;
    case CL_INVALID_DEVICE: name = "CL_INVALID_DEVICE"; break;
    case CL_INVALID_BINARY: name = "CL_INVALID_BINARY"; break;
    case CL_INVALID_BUILD_OPTIONS: name = "CL_INVALID_BUILD_OPTIONS"; break;
    case CL_INVALID_PROGRAM: name = "CL_INVALID_PROGRAM"; break;
    case CL_INVALID_KERNEL_NAME: name = "CL_INVALID_KERNEL_NAME"; break;
    case CL_INVALID_KERNEL_ARGS: name = "CL_INVALID_KERNEL_ARGS"; break;
    case CL_INVALID_ARG_INDEX: name = "CL_INVALID_ARG_INDEX"; break;
    case CL_INVALID_ARG_VALUE: name = "CL_INVALID_ARG_VALUE"; break;
    case CL_INVALID_ARG_SIZE: name = "CL_INVALID_ARG_SIZE"; break;
    case CL_INVALID_WORK_GROUP_SIZE: name = "CL_INVALID_WORK_GROUP_SIZE"; break;
    case CL_INVALID_GLOBAL_WORK_SIZE: name = "CL_INVALID_GLOBAL_WORK_SIZE"; break;
    case CL_INVALID_BUFFER_SIZE: name = "CL_INVALID_BUFFER_SIZE"; break;
    case CL_INVALID_MEM_OBJECT: name = "CL_INVALID_MEM_OBJECT"; break;
    case CL_INVALID_COMMAND_QUEUE: name = "CL_INVALID_COMMAND_QUEUE"; break;
    case CL_INVALID_CONTEXT: name = "CL_INVALID_CONTEXT"; break;
    case CL_INVALID_EVENT: name = "CL_INVALID_EVENT"; break;
    case CL_INVALID_OPERATION: name = "CL_INVALID_OPERATION"; break;
    case -1001: name = "CL_PLATFORM_NOT_FOUND_KHR"; break;
    default: break;
  }
  return std::string(name ? name : "OpenCL error") + " (" + std::to_string(status) + ")";
}

std::string describe(const cl::Error& e, const std::string& context) {
  return context + ": " + e.what() + " failed with " + status_name(e.err());
}

std::vector<DeviceEntry> enumerate_devices() {
  std::vector<DeviceEntry> out;
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error&) {
    return out;  // no ICD or no platform
  }
  for (std::size_t p = 0; p < platforms.size(); ++p) {
    std::vector<cl::Device> devices;
    try {
      platforms[p].getDevices(CL_DEVICE_TYPE_ALL, &devices);
    } catch (const cl::Error&) {
      continue;  // a platform without devices
    }
    for (const cl::Device& d : devices) {
      DeviceEntry e;
      e.index = static_cast<int>(out.size());
      e.platform_index = static_cast<int>(p);
      e.platform = platforms[p];
      e.device = d;
      out.push_back(e);
    }
  }
  return out;
}

namespace {

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ' || s.back() == '\n')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && s[i] == ' ') ++i;
  return s.substr(i);
}

std::string device_type_name(cl_device_type t) {
  if (t & CL_DEVICE_TYPE_GPU) return "GPU";
  if (t & CL_DEVICE_TYPE_CPU) return "CPU";
  if (t & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
  return "other";
}

int default_device(const std::vector<DeviceEntry>& devices) {
  for (const DeviceEntry& e : devices) {
    if (e.device.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_GPU) return e.index;
  }
  return 0;
}

int requested_device(int option, const std::vector<DeviceEntry>& devices) {
  int index = option;
  std::string origin = "--device";
  if (index < 0) {
    if (const char* env = std::getenv("PLTRACK_OPENCL_DEVICE"); env && *env) {
      char* end = nullptr;
      const long v = std::strtol(env, &end, 10);
      if (*end != '\0' || v < 0) throw std::runtime_error("PLTRACK_OPENCL_DEVICE=\"" + std::string(env) + "\" is not a device index");
      index = static_cast<int>(v);
      origin = "PLTRACK_OPENCL_DEVICE";
    }
  }
  if (devices.empty()) {
    throw std::runtime_error(
        "no OpenCL device found (install an OpenCL driver, e.g. pocl-opencl-icd for the CPU, or a GPU driver)");
  }
  if (index < 0) return default_device(devices);
  if (index >= static_cast<int>(devices.size())) {
    throw std::runtime_error(origin + " " + std::to_string(index) + " is out of range: " +
                             std::to_string(devices.size()) + " OpenCL device(s) (pltrack devices lists them)");
  }
  return index;
}

std::uint64_t fnv1a(std::uint64_t h, const std::string& s) {
  for (const unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  h ^= 0xff;  // separator
  h *= 1099511628211ull;
  return h;
}

std::filesystem::path cache_dir() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::filesystem::path(x) / "pltrack";
  if (const char* home = std::getenv("HOME"); home && *home) return std::filesystem::path(home) / ".cache" / "pltrack";
  return {};
}

bool read_file(const std::filesystem::path& p, std::string& out) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return !out.empty();
}

// Best effort: a failure to write the cache never fails the run.
void write_file_quietly(const std::filesystem::path& p, const std::vector<unsigned char>& bytes) {
  std::error_code ec;
  std::filesystem::create_directories(p.parent_path(), ec);
  if (ec) return;
  const std::filesystem::path tmp = p.string() + "." + std::to_string(::getpid()) + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) return;
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ec);
      return;
    }
  }
  std::filesystem::rename(tmp, p, ec);
  if (ec) std::filesystem::remove(tmp, ec);
}

const char* kBuildOptions = "-cl-std=CL1.2";

}  // namespace

std::string describe_devices() {
  const std::vector<DeviceEntry> devices = enumerate_devices();
  std::ostringstream out;
  if (devices.empty()) {
    out << "no OpenCL platform or device found\n";
    return out.str();
  }
  const int def = default_device(devices);
  int last_platform = -1;
  for (const DeviceEntry& e : devices) {
    if (e.platform_index != last_platform) {
      last_platform = e.platform_index;
      out << "platform " << e.platform_index << ": " << trim(e.platform.getInfo<CL_PLATFORM_NAME>()) << " ("
          << trim(e.platform.getInfo<CL_PLATFORM_VERSION>()) << ")\n";
    }
    const cl::Device& d = e.device;
    out << "  device " << e.index << (e.index == def ? " [default]" : "") << ": " << trim(d.getInfo<CL_DEVICE_NAME>())
        << "\n    type " << device_type_name(d.getInfo<CL_DEVICE_TYPE>()) << ", "
        << trim(d.getInfo<CL_DEVICE_VERSION>()) << ", " << trim(d.getInfo<CL_DEVICE_OPENCL_C_VERSION>())
        << ", driver " << trim(d.getInfo<CL_DRIVER_VERSION>()) << "\n    " << d.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>()
        << " compute units, " << (d.getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>() >> 20) << " MiB global memory, max work-group "
        << d.getInfo<CL_DEVICE_MAX_WORK_GROUP_SIZE>() << "\n";
  }
  out << "select with --device N or PLTRACK_OPENCL_DEVICE=N\n";
  return out.str();
}

std::vector<KernelSource> kernel_sources(const std::string& dir_option) {
  std::string dir = dir_option;
  if (dir.empty()) {
    if (const char* env = std::getenv("PLTRACK_KERNELS_DIR"); env && *env) dir = env;
  }
  std::vector<KernelSource> out;
  for (std::size_t i = 0; i < kEmbeddedKernelCount; ++i) {
    KernelSource s;
    s.name = kEmbeddedKernels[i].name;
    if (dir.empty()) {
      s.text = kEmbeddedKernels[i].text;
    } else {
      const std::filesystem::path p = std::filesystem::path(dir) / s.name;
      if (!read_file(p, s.text)) throw std::runtime_error("cannot read kernel source " + p.string());
    }
    out.push_back(std::move(s));
  }
  return out;
}

Runtime::Runtime(const RuntimeOptions& options) {
  const std::vector<DeviceEntry> devices = enumerate_devices();
  index_ = requested_device(options.device, devices);
  const DeviceEntry& entry = devices[static_cast<std::size_t>(index_)];
  device_ = entry.device;
  std::string dir = options.kernels_dir;
  if (dir.empty()) {
    if (const char* env = std::getenv("PLTRACK_KERNELS_DIR"); env && *env) dir = env;
  }
  sources_origin_ = dir.empty() ? "embedded" : dir;
  const std::vector<KernelSource> sources = kernel_sources(dir);
  try {
    device_name_ = trim(device_.getInfo<CL_DEVICE_NAME>());
    context_ = cl::Context(device_);
  } catch (const cl::Error& e) {
    throw std::runtime_error(describe(e, "OpenCL device " + std::to_string(index_)));
  }

  // One program from all sources, concatenated (the .cl files do not #include).
  std::string text;
  for (const KernelSource& s : sources) text += "/* ---- " + s.name + " ---- */\n" + s.text + "\n";

  const auto start = std::chrono::steady_clock::now();
  bool disk_cache = options.disk_cache;
  if (const char* env = std::getenv("PLTRACK_KERNEL_CACHE"); env && std::string(env) == "0") disk_cache = false;
  std::filesystem::path cache_file;
  cache_status_ = "off";
  if (disk_cache) {
    const std::filesystem::path dir_path = cache_dir();
    if (dir_path.empty()) {
      cache_status_ = "unavailable";
    } else {
      std::uint64_t h = 1469598103934665603ull;
      h = fnv1a(h, trim(entry.platform.getInfo<CL_PLATFORM_NAME>()));
      h = fnv1a(h, trim(entry.platform.getInfo<CL_PLATFORM_VERSION>()));
      h = fnv1a(h, device_name_);
      h = fnv1a(h, trim(device_.getInfo<CL_DEVICE_VERSION>()));
      h = fnv1a(h, trim(device_.getInfo<CL_DRIVER_VERSION>()));
      h = fnv1a(h, kBuildOptions);
      h = fnv1a(h, text);
      char name[64];
      std::snprintf(name, sizeof name, "opencl-%016llx.bin", static_cast<unsigned long long>(h));
      cache_file = dir_path / name;
      std::string bin;
      if (read_file(cache_file, bin)) {
        try {
          cl::Program::Binaries binaries{std::vector<unsigned char>(bin.begin(), bin.end())};
          cl::Program p(context_, {device_}, binaries);
          p.build({device_}, kBuildOptions);
          program_ = p;
          cache_status_ = "hit";
        } catch (const cl::Error&) {
          cache_status_ = "miss";  // stale or foreign binary: build from source below
        }
      } else {
        cache_status_ = "miss";
      }
    }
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
    if (!cache_file.empty()) {
      try {
        const std::vector<std::vector<unsigned char>> bins = program_.getInfo<CL_PROGRAM_BINARIES>();
        if (bins.size() == 1 && !bins[0].empty()) write_file_quietly(cache_file, bins[0]);
      } catch (const cl::Error&) {
      }
    }
  }
  build_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::shared_ptr<const Runtime> make_runtime(const RuntimeOptions& options) { return std::make_shared<Runtime>(options); }

}  // namespace pltrack::opencl
