// The contention guard (tbb/contention_guard.hpp): its policy on scripted
// figures, and the OS's figures it reads on a machine where two threads
// share a core.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "tbb/contention_guard.hpp"
#include "tests/tbb/scripted_contention.hpp"

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#include <unistd.h>
#endif

namespace pltrack {
namespace {

using test::ScriptedContention;
constexpr std::uint64_t kMs = 1'000'000;

// Batch boundaries at 0, 10, 20, ... ms of scripted time (at_batch k judges
// the period [k - 1, k) * 10 ms); returns the solo state after each.
std::vector<bool> run_batches(ContentionGuard& guard, ScriptedContention& s, int batches) {
  std::vector<bool> solo;
  for (int i = 0; i < batches; ++i) {
    s.t = static_cast<std::uint64_t>(i) * s.step;
    guard.at_batch();
    solo.push_back(guard.solo());
  }
  return solo;
}

int count_solo(const std::vector<bool>& v) {
  int n = 0;
  for (const bool b : v) n += b ? 1 : 0;
  return n;
}

TEST(ContentionGuard, FreeCoresStayParallel) {
  // Delays of 10 % (wake-ups) and a first period of 40 % (the workers' start).
  auto s = std::make_shared<ScriptedContention>(10 * kMs);
  s->delay_share = [](int period) { return period == 0 ? 0.40 : 0.10; };
  ContentionGuard guard(2, {}, s);
  EXPECT_FALSE(guard.solo());
  EXPECT_EQ(count_solo(run_batches(guard, *s, 200)), 0);
  EXPECT_EQ(guard.switches_to_solo(), 0u);
}

TEST(ContentionGuard, TwoContendedPeriodsOrOneAtTwiceTheLimitGoSolo) {
  {  // 30 %: the second period in a row decides
    auto s = std::make_shared<ScriptedContention>(10 * kMs);
    s->delay_share = [](int period) { return period >= 5 ? 0.30 : 0.0; };
    s->free_cores = [](int period) { return period >= 5 ? 0.0 : 1.0; };
    ContentionGuard guard(2, {}, s);
    const auto solo = run_batches(guard, *s, 12);
    // at_batch k (k >= 1) judges period k - 1; periods 5 and 6 are contended.
    for (int k = 0; k < 12; ++k) EXPECT_EQ(solo[static_cast<std::size_t>(k)], k >= 7) << "batch " << k;
  }
  {  // a single period at 30 % (a kernel thread): stays parallel
    auto s = std::make_shared<ScriptedContention>(10 * kMs);
    s->delay_share = [](int period) { return period == 5 ? 0.30 : 0.0; };
    ContentionGuard guard(2, {}, s);
    EXPECT_EQ(count_solo(run_batches(guard, *s, 30)), 0);
  }
  {  // 60 %: at once
    auto s = std::make_shared<ScriptedContention>(10 * kMs);
    s->delay_share = [](int period) { return period >= 5 ? 0.60 : 0.0; };
    s->free_cores = [](int period) { return period >= 5 ? 0.0 : 1.0; };
    ContentionGuard guard(2, {}, s);
    const auto solo = run_batches(guard, *s, 12);
    for (int k = 0; k < 12; ++k) EXPECT_EQ(solo[static_cast<std::size_t>(k)], k >= 6) << "batch " << k;
  }
}

TEST(ContentionGuard, BackToParallelOnceACoreIsFreeAndAProbeDecidesAtOnce) {
  // Contended (60 %) in periods 3-29 and again from 60 on; a core is idle
  // again from period 30 to 59.
  auto s = std::make_shared<ScriptedContention>(10 * kMs);
  const auto busy = [](int period) { return (period >= 3 && period < 30) || period >= 60; };
  s->delay_share = [busy](int period) { return busy(period) ? 0.60 : 0.0; };
  s->free_cores = [busy](int period) { return busy(period) ? 0.0 : 1.0; };
  ContentionGuard guard(2, {}, s);
  const auto solo = run_batches(guard, *s, 100);
  EXPECT_FALSE(solo[3]);
  EXPECT_TRUE(solo[4]);
  EXPECT_TRUE(solo[29]);
  // The looks find the core free from period 30: the third in a row is at 32
  // (before the idle window that ends at 34).
  int back = -1;
  for (int k = 30; k < 60 && back < 0; ++k) {
    if (!solo[static_cast<std::size_t>(k)]) back = k;
  }
  EXPECT_EQ(back, 32);
  for (int k = back; k <= 60; ++k) EXPECT_FALSE(solo[static_cast<std::size_t>(k)]) << "batch " << k;
  EXPECT_TRUE(solo[61]) << "the contention is back: the first contended period decides";
  EXPECT_EQ(guard.switches_to_solo(), 2u);
}

TEST(ContentionGuard, BusyCoresAtTheStartStartSolo) {
  auto s = std::make_shared<ScriptedContention>(10 * kMs);
  s->core_count = 2;
  s->runnable = 2;  // this thread and another: no core for the helper
  s->free_cores = [](int period) { return period >= 20 ? 1.0 : 0.0; };
  ContentionGuard guard(2, {}, s);
  EXPECT_TRUE(guard.solo());
  const auto solo = run_batches(guard, *s, 60);
  EXPECT_TRUE(solo[15]);
  EXPECT_FALSE(solo[45]);
  // A passing thread in one of the three looks does not count.
  auto once = std::make_shared<ScriptedContention>(10 * kMs);
  once->runnable_looks = {3, 1, 2};
  EXPECT_FALSE(ContentionGuard(2, {}, once).solo());
  // With 8 cores, 8 threads: 3 other runnable threads leave 4 free cores
  // for 7 helpers (more than half): parallel; 4 leave 3: solo.
  auto eight = std::make_shared<ScriptedContention>(10 * kMs);
  eight->core_count = 8;
  eight->runnable = 4;
  EXPECT_FALSE(ContentionGuard(8, {}, eight).solo());
  eight->runnable = 5;
  EXPECT_TRUE(ContentionGuard(8, {}, eight).solo());
}

TEST(ContentionGuard, AThreadPassingAtTheStartCostsThreePeriods) {
  // The looks at the start found another thread; it has gone by the first
  // period: three periods in a row with the core free end the solo stretch.
  auto s = std::make_shared<ScriptedContention>(10 * kMs);
  s->runnable_looks = {2, 2, 2};
  ContentionGuard guard(2, {}, s);
  EXPECT_TRUE(guard.solo());
  const auto solo = run_batches(guard, *s, 20);
  EXPECT_TRUE(solo[2]);
  for (int k = 3; k < 20; ++k) EXPECT_FALSE(solo[static_cast<std::size_t>(k)]) << "batch " << k;
}

TEST(ContentionGuard, WithoutIdleFiguresTheStretchDoubles) {
  auto s = std::make_shared<ScriptedContention>(10 * kMs);
  s->delay_share = [](int) { return 0.60; };
  s->idle_known = false;
  s->runnable = 2;  // the looks never find the core free: only the stretch ends
  ContentionGuardOptions o;
  o.first_solo_ns = 50 * kMs;
  o.max_solo_ns = 200 * kMs;
  ContentionGuard guard(2, o, s);
  const auto solo = run_batches(guard, *s, 200);
  // Parallel stretches (probes) of one period between solo stretches of
  // 5, 10, 20, 20, ... periods.
  std::vector<int> stretches;
  int run = 0;
  for (std::size_t k = 0; k < solo.size(); ++k) {
    if (solo[k]) {
      ++run;
    } else if (run > 0) {
      stretches.push_back(run);
      run = 0;
    }
  }
  ASSERT_GE(stretches.size(), 4u);
  EXPECT_NEAR(stretches[0], 5, 1);
  EXPECT_NEAR(stretches[1], 10, 1);
  EXPECT_NEAR(stretches[2], 20, 1);
  EXPECT_NEAR(stretches[3], 20, 1);
}

TEST(ContentionGuard, HalfTheHelpersMustWait) {
  // 8 threads: one delayed thread of 8 is not contention, four are.
  for (const int delayed : {1, 3, 4, 8}) {
    auto s = std::make_shared<ScriptedContention>(10 * kMs);
    s->core_count = 8;
    s->threads = 8;
    s->delayed_threads = delayed;
    s->delay_share = [](int period) { return period >= 2 ? 0.9 : 0.0; };
    s->free_cores = [](int period) { return period >= 2 ? 0.0 : 7.0; };
    ContentionGuard guard(8, {}, s);
    EXPECT_EQ(count_solo(run_batches(guard, *s, 20)) > 0, delayed >= 4) << delayed << " delayed threads of 8";
  }
}

TEST(ContentionGuard, AnArenaLargerThanTheMachineIsLeftAlone) {
  // More threads than cores is oversubscribed on purpose (tests of other
  // schedules): the threads wait for each other, and the guard stays out.
  auto s = std::make_shared<ScriptedContention>(10 * kMs);
  s->core_count = 2;
  s->runnable = 3;
  s->delay_share = [](int) { return 1.0; };
  ContentionGuard guard(3, {}, s);
  EXPECT_FALSE(guard.solo());
  EXPECT_EQ(count_solo(run_batches(guard, *s, 50)), 0);
  ContentionGuard two(2, {}, s);
  EXPECT_TRUE(two.solo()) << "the same figures with one thread per core";
}

TEST(ContentionGuard, DisabledNeverSwitches) {
  auto s = std::make_shared<ScriptedContention>(10 * kMs);
  s->runnable = 5;
  s->delay_share = [](int) { return 1.0; };
  ContentionGuardOptions o;
  o.enabled = false;
  ContentionGuard guard(2, o, s);
  EXPECT_EQ(count_solo(run_batches(guard, *s, 50)), 0);
}

#if defined(__linux__)
// Two threads spinning on one core: each waits for it about half the time,
// and the source sees it through descriptors the threads opened themselves.
TEST(SchedstatSource, SeesTwoThreadsSharingACore) {
  SchedstatSource source;
  if (!source.has_delays()) GTEST_SKIP() << "no /proc/thread-self/schedstat (a kernel without CONFIG_SCHED_INFO)";
  cpu_set_t one;
  CPU_ZERO(&one);
  const int cpu = sched_getcpu();
  ASSERT_GE(cpu, 0);
  CPU_SET(cpu, &one);
  cpu_set_t before;
  ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof before, &before), 0);
  if (pthread_setaffinity_np(pthread_self(), sizeof one, &one) != 0) GTEST_SKIP() << "cannot pin threads here";
  std::vector<std::uint64_t> delays;
  source.enlist();
  std::atomic<bool> ready{false}, go{false}, spun{false}, read{false};
  std::thread other([&] {
    pthread_setaffinity_np(pthread_self(), sizeof one, &one);
    source.enlist();
    ready = true;
    while (!go) std::this_thread::yield();
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
    while (std::chrono::steady_clock::now() < end) {
    }
    spun = true;
    while (!read) std::this_thread::sleep_for(std::chrono::milliseconds(1));  // alive until its figures are read
  });
  while (!ready) std::this_thread::yield();
  source.delays_since_last(delays);  // from here on
  go = true;
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
  while (std::chrono::steady_clock::now() < end) {
  }
  while (!spun) std::this_thread::yield();
  pthread_setaffinity_np(pthread_self(), sizeof before, &before);
  source.delays_since_last(delays);
  read = true;
  other.join();
  ASSERT_EQ(delays.size(), 2u);
  // Each spun 200 ms on a shared core: together they waited about 200 ms.
  EXPECT_GT(delays[0] + delays[1], 60 * kMs) << delays[0] << " + " << delays[1] << " ns";
  // The descriptor of a thread that has exited is dropped. join() returns
  // when the kernel clears the thread's id, a little before its /proc entry
  // goes (longer on a loaded machine), so look again for a while.
  source.delays_since_last(delays);
  for (int i = 0; i < 200 && delays.size() != 1u; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    source.delays_since_last(delays);
  }
  EXPECT_EQ(delays.size(), 1u);
}

// The machine's idle time as /proc/stat gives it (idle + iowait, in ns).
std::uint64_t proc_stat_idle_ns() {
  std::ifstream in("/proc/stat");
  std::string cpu;
  std::uint64_t f[5] = {};
  in >> cpu >> f[0] >> f[1] >> f[2] >> f[3] >> f[4];
  if (!in || cpu != "cpu") return ContentionSource::kUnknown;
  return (f[3] + f[4]) * (1'000'000'000ull / static_cast<std::uint64_t>(::sysconf(_SC_CLK_TCK)));
}

TEST(SchedstatSource, CountsIdleTimeAndRunnableThreads) {
  SchedstatSource source;
  const std::uint64_t before = proc_stat_idle_ns();
  const std::uint64_t idle = source.idle_ns();
  const std::uint64_t after = proc_stat_idle_ns();
  if (idle == ContentionSource::kUnknown || before == ContentionSource::kUnknown) GTEST_SKIP() << "no /proc/stat";
  // /proc/stat's idle and iowait fields, read between two reads of them
  // (the machine's idleness itself is not up to the test: a loaded machine
  // may have none for seconds).
  EXPECT_GE(idle, before);
  EXPECT_LE(idle, after);
  EXPECT_GE(source.idle_ns(), idle) << "never goes back";
  const std::uint64_t r = source.runnable_now();
  ASSERT_NE(r, ContentionSource::kUnknown);
  EXPECT_GE(r, 1u) << "this thread runs";
  EXPECT_GE(source.cores(), 1);
}
#endif

}  // namespace
}  // namespace pltrack
