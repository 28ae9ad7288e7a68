// The tbb backend's loop for the ticks' per-line work (TbbBackend::Loop):
// blocks claimed from a counter by the calling thread, by tasks of the arena
// and by the worker filtering ahead. What the tracker relies on: every index
// once, slots in range and distinct among bodies that run at the same time,
// and a body's exception back on the calling thread, with the loop usable
// again afterwards.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <stdexcept>
#include <vector>

#include "tbb/tbb_backend.hpp"

namespace pltrack {
namespace {

TEST(TbbLoop, EveryIndexOnceWithDistinctSlots) {
  // One thread runs the reference's path: no loop, the ticks on the calling thread.
  EXPECT_EQ(TbbBackend(SensorSize{64, 48}, Params{}, TbbOptions{.threads = 1}).parallel_loop(), nullptr);
  for (const int threads : {2, 3, 8}) {
    auto backend = std::make_unique<TbbBackend>(SensorSize{64, 48}, Params{}, TbbOptions{.threads = threads, .guard = {.enabled = false}});
    ParallelLoop& loop = *backend->parallel_loop();
    ASSERT_EQ(loop.slots(), threads);
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{64}, std::size_t{1000}}) {
      std::vector<std::atomic<int>> calls(n);
      std::vector<std::atomic<bool>> busy(static_cast<std::size_t>(threads));
      std::atomic<int> bad_slots{0}, shared_slots{0};
      loop.run(n, [&](int slot, std::size_t begin, std::size_t end) {
        if (slot < 0 || slot >= threads) {
          ++bad_slots;
          return;
        }
        if (busy[static_cast<std::size_t>(slot)].exchange(true)) ++shared_slots;
        for (std::size_t i = begin; i < end; ++i) calls[i].fetch_add(1);
        busy[static_cast<std::size_t>(slot)].store(false);
      });
      EXPECT_EQ(bad_slots.load(), 0) << threads << " threads, n " << n;
      EXPECT_EQ(shared_slots.load(), 0) << threads << " threads, n " << n;
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(calls[i].load(), 1) << threads << " threads, n " << n << ", index " << i;
    }
  }
}

TEST(TbbLoop, ABodysExceptionReachesTheCaller) {
  for (const int threads : {2, 3}) {
    auto backend = std::make_unique<TbbBackend>(SensorSize{64, 48}, Params{}, TbbOptions{.threads = threads, .guard = {.enabled = false}});
    ParallelLoop& loop = *backend->parallel_loop();
    EXPECT_THROW(loop.run(100,
                          [](int, std::size_t begin, std::size_t end) {
                            for (std::size_t i = begin; i < end; ++i) {
                              if (i == 37) throw std::runtime_error("body failed");
                            }
                          }),
                 std::runtime_error)
        << threads << " threads";
    std::atomic<std::size_t> covered{0};
    loop.run(100, [&](int, std::size_t begin, std::size_t end) { covered += end - begin; });
    EXPECT_EQ(covered.load(), 100u) << threads << " threads: the loop after the failure";
  }
}

}  // namespace
}  // namespace pltrack
