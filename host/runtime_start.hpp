// The OpenCL runtime brought up on a thread of its own, so that a tracking
// run need not wait for it: with PoCL, loading the platform (LLVM among it),
// the context and the program takes 40-60 ms, as long as tracking a short
// recording. The OpenCL backend meanwhile filters and matches on the host
// with the reference's code and hands over to the device at an input batch
// boundary once the runtime is up (host/opencl_backend.hpp).
#pragma once

#include <exception>
#include <future>
#include <memory>
#include <thread>

#include "host/runtime.hpp"

namespace pltrack::opencl {

class RuntimeStart {
 public:
  // Starts bringing up a runtime for `options` on a new thread.
  explicit RuntimeStart(const RuntimeOptions& options);
  // A runtime that is already up (ready() at once).
  explicit RuntimeStart(std::shared_ptr<const Runtime> runtime);
  // Waits for the thread: a process never exits while it is inside the
  // OpenCL platform.
  ~RuntimeStart();
  RuntimeStart(const RuntimeStart&) = delete;
  RuntimeStart& operator=(const RuntimeStart&) = delete;

  // Whether get() would return at once (with the runtime or its error).
  bool ready() const;
  // The runtime, waiting for it if need be; rethrows the error that stopped
  // it (no device, kernels that do not build), on every call.
  std::shared_ptr<const Runtime> get() const;

 private:
  std::shared_future<std::shared_ptr<const Runtime>> result_;
  std::thread thread_;
};

}  // namespace pltrack::opencl
