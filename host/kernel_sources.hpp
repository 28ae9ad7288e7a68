// The OpenCL C sources of kernels/: embedded into the library at build time,
// or read from a directory (development: edit a .cl file, rerun, no rebuild).
#pragma once

#include <string>
#include <vector>

namespace pltrack::opencl {

// One kernel source file (name as in kernels/, text).
struct KernelSource {
  std::string name;
  std::string text;
};

// The kernel sources in build order (shared_types.h first): read from `dir`
// when it is not empty, else the embedded copies. Throws std::runtime_error
// naming a file that cannot be read.
std::vector<KernelSource> kernel_sources(const std::string& dir);

// All sources as one program text (the .cl files do not #include each other).
std::string program_text(const std::vector<KernelSource>& sources);

}  // namespace pltrack::opencl
