#include "pipeline/backends.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "reference/reference_backend.hpp"
#ifdef PLTRACK_HAVE_OPENCL
#include "host/device_list.hpp"
#include "host/opencl_backend.hpp"
#include "host/runtime_start.hpp"
#endif
#ifdef PLTRACK_HAVE_TBB
#include "tbb/tbb_backend.hpp"
#endif

namespace pltrack {

BackendFactory::BackendFactory(BackendOptions options) : options_(std::move(options)) {}
BackendFactory::~BackendFactory() = default;

std::vector<std::string> BackendFactory::available() {
  std::vector<std::string> names = {"auto", "reference"};
#ifdef PLTRACK_HAVE_TBB
  names.push_back("tbb");
#endif
#ifdef PLTRACK_HAVE_OPENCL
  names.push_back("opencl");
#endif
  return names;
}

namespace {

#ifdef PLTRACK_HAVE_OPENCL
// Whether an OpenCL GPU may be here, without bringing up a platform (that
// costs 40 ms with PoCL, more than a short run): an ICD other than PoCL's,
// PoCL's CUDA driver (a Jetson), or an NVIDIA device node; then the devices
// are listed to be sure.
bool gpu_present() {
  if (std::getenv("PLTRACK_OPENCL_DEVICE")) return true;  // the user named one
  namespace fs = std::filesystem;
  std::error_code ec;
  bool maybe = fs::exists("/dev/nvidia0", ec) || fs::exists("/dev/nvhost-ctrl-gpu", ec) || fs::exists("/dev/kfd", ec);
  for (const auto& e : fs::directory_iterator("/etc/OpenCL/vendors", ec)) {
    const std::string f = e.path().filename().string();
    if (f.find("pocl") == std::string::npos) maybe = true;
  }
  if (const char* d = std::getenv("POCL_DEVICES"); d && std::string(d).find("cuda") != std::string::npos) maybe = true;
  if (!maybe) return false;
  for (const opencl::DeviceEntry& d : opencl::enumerate_devices()) {
    if (d.device.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_GPU) return true;
  }
  return false;
}
#endif

}  // namespace

std::string BackendFactory::resolve(const std::string& name) {
  if (name != "auto") return name;
#ifdef PLTRACK_HAVE_OPENCL
  if (gpu_present()) return "opencl";
#endif
#ifdef PLTRACK_HAVE_TBB
  if (std::thread::hardware_concurrency() >= 2) return "tbb";
#endif
  return "reference";
}

std::unique_ptr<Backend> BackendFactory::make(const std::string& requested, SensorSize sensor, const Params& params) {
  const std::string name = resolve(requested);
  if (name == "reference") return std::make_unique<ReferenceBackend>(sensor, params);
#ifdef PLTRACK_HAVE_TBB
  if (name == "tbb") {
    TbbOptions to = TbbOptions::design(options_.tbb_design, options_.threads);
    to.guard.enabled = options_.tbb_guard;
    return std::make_unique<TbbBackend>(sensor, params, to);
  }
#endif
#ifdef PLTRACK_HAVE_OPENCL
  if (name == "opencl") {
    if (!opencl_start_) {
      opencl::RuntimeOptions ro;
      ro.device = options_.device;
      ro.kernels_dir = options_.kernels_dir;
      ro.compute_units = options_.opencl_compute_units;
      opencl_start_ = std::make_shared<opencl::RuntimeStart>(ro);
    }
    opencl::OpenClOptions oo;
    if (options_.opencl_match_min >= 0) oo.match_min_events = static_cast<std::size_t>(options_.opencl_match_min);
    if (options_.opencl_filter_piece > 0) oo.filter_piece = options_.opencl_filter_piece;
    if (options_.opencl_read_ahead >= 0) oo.read_ahead = static_cast<std::size_t>(options_.opencl_read_ahead);
    if (options_.opencl_filter_kernels >= 0) {
      oo.filter_kernels = options_.opencl_filter_kernels == 0   ? opencl::FilterKernels::Events
                          : options_.opencl_filter_kernels == 1 ? opencl::FilterKernels::Tiles
                                                                : opencl::FilterKernels::Serial;
    }
    // Blocking: the runtime's errors come from here, before any event.
    if (!options_.opencl_async_start) return std::make_unique<opencl::OpenClBackend>(opencl_start_->get(), sensor, params, oo);
    return std::make_unique<opencl::OpenClBackend>(opencl_start_, sensor, params, oo);
  }
#endif
  std::string list;
  for (const std::string& n : available()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown backend \"" + name + "\" (available: " + list + ")");
}

}  // namespace pltrack
