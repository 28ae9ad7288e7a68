#include "host/runtime_start.hpp"

#include <signal.h>

#include <chrono>

namespace pltrack::opencl {

namespace {

// LLVM (PoCL's compiler) gives the thread that first loads it a signal
// stack of its own, taken from the heap. When a thread ends, the address
// sanitizer unmaps the thread's signal stack as if it were its own mapping:
// on a heap block that fails and the process aborts. So the start thread
// puts back the signal stack it had before it ends (LLVM keeps a pointer to
// its block: no leak).
class SignalStackKept {
 public:
  SignalStackKept() : saved_(sigaltstack(nullptr, &old_) == 0) {}
  ~SignalStackKept() {
    if (saved_) sigaltstack(&old_, nullptr);
  }
  SignalStackKept(const SignalStackKept&) = delete;
  SignalStackKept& operator=(const SignalStackKept&) = delete;

 private:
  stack_t old_{};
  bool saved_;
};

}  // namespace

RuntimeStart::RuntimeStart(const RuntimeOptions& options) {
  std::packaged_task<std::shared_ptr<const Runtime>()> task([options] {
    const SignalStackKept kept;
    return make_runtime(options);
  });
  result_ = task.get_future().share();
  thread_ = std::thread(std::move(task));
}

RuntimeStart::RuntimeStart(std::shared_ptr<const Runtime> runtime) {
  std::promise<std::shared_ptr<const Runtime>> p;
  p.set_value(std::move(runtime));
  result_ = p.get_future().share();
}

RuntimeStart::~RuntimeStart() {
  if (thread_.joinable()) thread_.join();
}

bool RuntimeStart::ready() const { return result_.wait_for(std::chrono::seconds(0)) == std::future_status::ready; }

std::shared_ptr<const Runtime> RuntimeStart::get() const { return result_.get(); }

}  // namespace pltrack::opencl
