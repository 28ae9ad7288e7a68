// pltrack devices: the OpenCL platforms and devices, numbered as --device N
// (and PLTRACK_OPENCL_DEVICE) of `pltrack track --backend opencl` count them.
#include <cstdio>

#include "apps/commands.hpp"
#ifdef PLTRACK_HAVE_OPENCL
#include "host/runtime.hpp"
#endif

namespace pltrack::cli {

int cmd_devices(Args& args) {
  args.positionals(0, 0);
#ifdef PLTRACK_HAVE_OPENCL
  const std::string report = opencl::describe_devices();
  std::fputs(report.c_str(), stdout);
  return opencl::enumerate_devices().empty() ? 1 : 0;
#else
  std::fputs("pltrack was built without OpenCL (-DPLTRACK_OPENCL=OFF)\n", stdout);
  return 1;
#endif
}

}  // namespace pltrack::cli
