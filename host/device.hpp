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

// A piece of an input batch, filtered by one sequence of filter launches:
// events [begin, end); `written` completes when its verdicts are on the
// device (a match launch on another queue waits for it), `read` when they
// are in pass_host.
struct FilterPiece {
  std::size_t begin = 0, end = 0;
  cl::Event written, read;
};

// The events of one input batch on the device (what prepare() uploads) and
// the filter verdicts, on the device and read back.
struct DeviceBatch {
  DeviceBuffer t, x, y, p, pass;
  std::size_t n = 0;
  std::vector<std::uint8_t> pass_host;  // filled by non-blocking reads, piece after piece
  std::vector<FilterPiece> pieces;      // in stream order, covering [0, n)
  cl::Event pass_ready;                 // the last piece's read: every verdict is in pass_host
};

enum class Stage : int { Filter = 0, Match = 1, Transfer = 2, Delta = 3 };  // Delta: match launches for new objects

// Collects enqueued commands and, once they completed, adds their device
// time (CL_PROFILING_COMMAND_START..END) per stage. Timing is only reported.
class Profiler {
 public:
  void add(Stage s, const cl::Event& e) { pending_.emplace_back(s, e); }
  // Waits for every pending command and books its duration (call it when
  // the device is idle anyway: it blocks).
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
inline std::size_t local_size_for(const cl::Kernel& k, const cl::Device& d, std::size_t cap = 64) {
  const std::size_t limit = k.getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(d);
  std::size_t l = 1;
  while (l * 2 <= limit && l * 2 <= cap) l *= 2;
  return l;
}

// A kernel with its work-group size and a one-call argument setter.
class KernelFn {
 public:
  KernelFn() = default;
  // cap: the largest work-group size to use (a power of two; 64 by default).
  KernelFn(const cl::Program& program, const char* name, const cl::Device& device, std::size_t cap = 64)
      : kernel_(program, name), local_(local_size_for(kernel_, device, cap)) {}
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
// Returns the launch's event (null when n is 0); it waits for `after` first.
inline cl::Event launch(const cl::CommandQueue& q, const KernelFn& k, std::size_t n, Stage stage, Profiler& prof,
                        const std::vector<cl::Event>* after = nullptr) {
  if (n == 0) return cl::Event();
  const std::size_t local = k.local();
  cl::Event ev;
  q.enqueueNDRangeKernel(k.kernel(), cl::NullRange, cl::NDRange(((n + local - 1) / local) * local), cl::NDRange(local),
                         after && !after->empty() ? after : nullptr, &ev);
  prof.add(stage, ev);
  return ev;
}

template <class T>
void write_async(const cl::CommandQueue& q, const cl::Buffer& b, const std::vector<T>& v, std::size_t from,
                 std::size_t count, Profiler& prof, const std::vector<cl::Event>* after = nullptr) {
  if (count == 0) return;
  cl::Event ev;
  q.enqueueWriteBuffer(b, CL_FALSE, from * sizeof(T), count * sizeof(T), v.data() + from,
                       after && !after->empty() ? after : nullptr, &ev);
  prof.add(Stage::Transfer, ev);
}

}  // namespace pltrack::opencl
