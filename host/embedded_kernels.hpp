// The kernel sources, embedded at build time (kernels/embed.cmake turns each
// file of kernels/ into a raw string literal), in build order.
#pragma once

#include <cstddef>

namespace pltrack::opencl {

struct EmbeddedKernel {
  const char* name;  // file name in kernels/
  const char* text;
};

extern const EmbeddedKernel kEmbeddedKernels[];
extern const std::size_t kEmbeddedKernelCount;

}  // namespace pltrack::opencl
