#include "host/runtime_start.hpp"

#include <chrono>

namespace pltrack::opencl {

RuntimeStart::RuntimeStart(const RuntimeOptions& options) {
  std::packaged_task<std::shared_ptr<const Runtime>()> task([options] { return make_runtime(options); });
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
