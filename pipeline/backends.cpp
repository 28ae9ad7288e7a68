#include "pipeline/backends.hpp"

#include <stdexcept>

#include "reference/reference_backend.hpp"
#ifdef PLTRACK_HAVE_OPENCL
#include "host/opencl_backend.hpp"
#endif
#ifdef PLTRACK_HAVE_TBB
#include "tbb/tbb_backend.hpp"
#endif

namespace pltrack {

BackendFactory::BackendFactory(BackendOptions options) : options_(std::move(options)) {}
BackendFactory::~BackendFactory() = default;

std::vector<std::string> BackendFactory::available() {
  std::vector<std::string> names = {"reference"};
#ifdef PLTRACK_HAVE_TBB
  names.push_back("tbb");
#endif
#ifdef PLTRACK_HAVE_OPENCL
  names.push_back("opencl");
#endif
  return names;
}

std::unique_ptr<Backend> BackendFactory::make(const std::string& name, SensorSize sensor, const Params& params) {
  if (name == "reference") return std::make_unique<ReferenceBackend>(sensor, params);
#ifdef PLTRACK_HAVE_TBB
  if (name == "tbb") {
    TbbOptions to;
    to.threads = options_.threads;
    return std::make_unique<TbbBackend>(sensor, params, to);
  }
#endif
#ifdef PLTRACK_HAVE_OPENCL
  if (name == "opencl") {
    if (!opencl_runtime_) {
      opencl::RuntimeOptions ro;
      ro.device = options_.device;
      ro.kernels_dir = options_.kernels_dir;
      ro.compute_units = options_.opencl_compute_units;
      opencl_runtime_ = opencl::make_runtime(ro);
    }
    opencl::OpenClOptions oo;
    if (options_.opencl_match_min >= 0) oo.match_min_events = static_cast<std::size_t>(options_.opencl_match_min);
    if (options_.opencl_filter_piece > 0) oo.filter_piece = options_.opencl_filter_piece;
    if (options_.opencl_filter_kernels >= 0) {
      opencl::FilterLayout layout = opencl::default_filter_layout(opencl_runtime_->device());
      layout.kernels = options_.opencl_filter_kernels == 0   ? opencl::FilterKernels::Events
                       : options_.opencl_filter_kernels == 1 ? opencl::FilterKernels::Tiles
                                                             : opencl::FilterKernels::Serial;
      oo.filter_layout = layout;
    }
    return std::make_unique<opencl::OpenClBackend>(opencl_runtime_, sensor, params, oo);
  }
#endif
  std::string list;
  for (const std::string& n : available()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown backend \"" + name + "\" (available: " + list + ")");
}

}  // namespace pltrack
