// Small RAII helpers over the OpenCL C++ bindings: buffers that grow
// geometrically, the device copy of an input batch, kernel launches without a
// work-group size, and profiling of enqueued commands.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "host/cl.hpp"

namespace pltrack::opencl {

// A device buffer whose capacity only grows (at least doubling), so that a
// stream of batches allocates O(log n) times. Growing drops the contents.
class DeviceBuffer {
 public:
  // Returns true when the buffer was (re)allocated.
  bool ensure(const cl::Context& ctx, std::size_t bytes) {
    if (capacity_ >= bytes && capacity_ > 0) return false;
    std::size_t cap = capacity_ * 2;
    if (cap < bytes) cap = bytes;
    if (cap < 256) cap = 256;
    buffer_ = cl::Buffer(ctx, CL_MEM_READ_WRITE, cap);
    capacity_ = cap;
    return true;
  }
  const cl::Buffer& get() const { return buffer_; }
  std::size_t capacity() const { return capacity_; }

 private:
  cl::Buffer buffer_;
  std::size_t capacity_ = 0;
};

// The events of one input batch on the device (what prepare() uploads) and
// the filter verdicts, on the device and read back.
struct DeviceBatch {
  DeviceBuffer t, x, y, p, pass;
  std::size_t n = 0;
  std::vector<std::uint8_t> pass_host;  // filled by a non-blocking read; valid once `pass_ready` completed
  cl::Event pass_ready;
};

enum class Stage : int { Filter = 0, Match = 1, Transfer = 2, Delta = 3 };  // Delta: match launches for new objects

// Collects enqueued commands and, once they completed, adds their device
// time (CL_PROFILING_COMMAND_START..END) per stage. Timing is only reported.
class Profiler {
 public:
  void add(Stage s, const cl::Event& e) { pending_.emplace_back(s, e); }
  // Waits for every pending command and books its duration.
  void harvest() {
    for (auto& [stage, ev] : pending_) {
      try {
        ev.wait();
        const cl_ulong a = ev.getProfilingInfo<CL_PROFILING_COMMAND_START>();
        const cl_ulong b = ev.getProfilingInfo<CL_PROFILING_COMMAND_END>();
        if (b > a) seconds_[static_cast<int>(stage)] += static_cast<double>(b - a) * 1e-9;
      } catch (const cl::Error&) {
        // profiling unavailable: the figure stays a lower bound
      }
    }
    pending_.clear();
  }
  double seconds(Stage s) const { return seconds_[static_cast<int>(s)]; }

 private:
  std::vector<std::pair<Stage, cl::Event>> pending_;
  double seconds_[4] = {};
};

// The work-group size used for every 1-D launch: 64, or the largest power of
// two the kernel allows on this device when that is less (queried, never
// assumed). An explicit size keeps implementations that compile per
// work-group size (PoCL) from compiling a variant per global size.
inline std::size_t local_size_for(const cl::Kernel& k, const cl::Device& d) {
  const std::size_t limit = k.getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(d);
  std::size_t l = 1;
  while (l * 2 <= limit && l * 2 <= 64) l *= 2;
  return l;
}

// A kernel with its work-group size and a one-call argument setter.
class KernelFn {
 public:
  KernelFn() = default;
  KernelFn(const cl::Program& program, const char* name, const cl::Device& device)
      : kernel_(program, name), local_(local_size_for(kernel_, device)) {}
  template <class... A>
  void set_args(const A&... a) {
    cl_uint i = 0;
    (kernel_.setArg(i++, a), ...);
  }
  const cl::Kernel& kernel() const { return kernel_; }
  std::size_t local() const { return local_; }

 private:
  cl::Kernel kernel_;
  std::size_t local_ = 1;
};

// One work-item per element, global size rounded up to the work-group size
// (the kernels bound-check).
inline void launch(const cl::CommandQueue& q, const KernelFn& k, std::size_t n, Stage stage, Profiler& prof) {
  if (n == 0) return;
  const std::size_t local = k.local();
  cl::Event ev;
  q.enqueueNDRangeKernel(k.kernel(), cl::NullRange, cl::NDRange(((n + local - 1) / local) * local), cl::NDRange(local),
                         nullptr, &ev);
  prof.add(stage, ev);
}

template <class T>
void write_async(const cl::CommandQueue& q, const cl::Buffer& b, const std::vector<T>& v, std::size_t from,
                 std::size_t count, Profiler& prof) {
  if (count == 0) return;
  cl::Event ev;
  q.enqueueWriteBuffer(b, CL_FALSE, from * sizeof(T), count * sizeof(T), v.data() + from, nullptr, &ev);
  prof.add(Stage::Transfer, ev);
}

}  // namespace pltrack::opencl
