// A ContentionSource on a script, for the guard's tests: a clock the test
// sets (or that steps with every look, for whole runs), and per 10 ms period
// the share of it the delayed threads waited for a core and the cores that
// were idle.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include "tbb/contention_guard.hpp"

namespace pltrack::test {

class ScriptedContention final : public ContentionSource {
 public:
  explicit ScriptedContention(std::uint64_t step_ns) : step(step_ns) {}

  std::uint64_t step;
  std::uint64_t t = 0;
  bool auto_step = false;  // every now_ns() first moves the clock one step on
  int threads = 2, delayed_threads = 1, core_count = 2;
  // Threads running now: runnable_looks one after the other, then
  // `runnable` if not 0, else this thread and those the free cores leave.
  std::uint64_t runnable = 0;
  std::vector<std::uint64_t> runnable_looks;
  bool idle_known = true;
  std::function<double(int)> delay_share = [](int) { return 0.0; };
  std::function<double(int)> free_cores = [](int) { return 1.0; };

  std::uint64_t now_ns() override {
    if (auto_step) t += step;
    return t;
  }
  void enlist() override {}
  void delays_since_last(std::vector<std::uint64_t>& out) override {
    const double d = integral(delay_share, last_delay_t_, t);
    last_delay_t_ = t;
    out.assign(static_cast<std::size_t>(threads), 0);
    for (int i = 0; i < std::min(threads, delayed_threads); ++i) out[static_cast<std::size_t>(i)] = static_cast<std::uint64_t>(d);
  }
  std::uint64_t idle_ns() override { return idle_known ? static_cast<std::uint64_t>(integral(free_cores, 0, t)) : kUnknown; }
  std::uint64_t runnable_now() override {
    if (look_ < runnable_looks.size()) return runnable_looks[look_++];
    if (runnable != 0) return runnable;
    const double others = static_cast<double>(core_count) - 1.0 - free_cores(static_cast<int>(t / step));
    return 1 + static_cast<std::uint64_t>(std::max(0.0, others + 0.5));
  }
  int cores() override { return core_count; }

 private:
  // The integral of f over [from, to), f constant over each period.
  double integral(const std::function<double(int)>& f, std::uint64_t from, std::uint64_t to) const {
    double sum = 0;
    for (std::uint64_t p = from / step; p * step < to; ++p) {
      const std::uint64_t a = std::max(from, p * step), b = std::min(to, (p + 1) * step);
      if (b > a) sum += f(static_cast<int>(p)) * static_cast<double>(b - a);
    }
    return sum;
  }
  std::uint64_t last_delay_t_ = 0;
  std::size_t look_ = 0;
};

}  // namespace pltrack::test
