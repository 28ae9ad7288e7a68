// The tbb backend's contention guard: whether the cores its threads would
// use are free. When the OS keeps those threads waiting for a core
// (another process on the second core, a host that gives the VM less than
// it has), every hand-over waits for a descheduled thread, and the parallel
// path became slower than the reference: dense-64 361 ms against 292 ms
// with a busy loop on the second vCPU (docs/tbb.md, "A busy core"). The
// guard then switches the backend to its solo path, the reference's work
// on the calling thread, until a core is free again. Only where work runs
// changes: the bytes are the same on either path.
//
// The signals are the OS's, not the throughput (which follows the input):
// - at the start, the number of runnable threads (/proc/stat,
//   procs_running): more than the free cores leave room for;
// - on the parallel path, the runqueue delay of each thread that works for
//   the backend (the time it was ready to run but had no core:
//   /proc/thread-self/schedstat, second field): near zero on free cores,
//   a large share of the elapsed time as soon as two runnable threads
//   share one;
// - on the solo path, the threads running beside the tracking thread
//   (procs_running, in 3 periods in a row) or the idle time of the
//   machine's cores (/proc/stat): a core has become free again.
// Where a figure is missing the guard does without it: no delay, it never
// leaves the parallel path; no idle time, it tries the parallel path again
// after a stretch that doubles while the contention lasts.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace pltrack {

// Where the guard gets its figures. Tests give their own.
class ContentionSource {
 public:
  static constexpr std::uint64_t kUnknown = ~std::uint64_t{0};
  virtual ~ContentionSource() = default;
  virtual std::uint64_t now_ns() = 0;  // monotonic
  // The calling thread works for the backend (called at the start of each
  // task a worker runs for it, and by the tracking thread): cheap once the
  // thread is known.
  virtual void enlist() = 0;
  // Per enlisted thread, the increase of its runqueue delay (ns) since the
  // previous call; only the tracking thread calls it.
  virtual void delays_since_last(std::vector<std::uint64_t>& out) = 0;
  // The idle time of all the machine's cores together so far (ns).
  virtual std::uint64_t idle_ns() = 0;
  // Threads ready to run or running on the machine now, the caller's
  // included.
  virtual std::uint64_t runnable_now() = 0;
  virtual int cores() = 0;
};

// The OS's figures (Linux: /proc/thread-self/schedstat of each enlisted
// thread, read through a descriptor opened by that thread, and /proc/stat;
// elsewhere none).
class SchedstatSource final : public ContentionSource {
 public:
  SchedstatSource();
  ~SchedstatSource() override;
  SchedstatSource(const SchedstatSource&) = delete;
  SchedstatSource& operator=(const SchedstatSource&) = delete;

  std::uint64_t now_ns() override;
  void enlist() override;
  void delays_since_last(std::vector<std::uint64_t>& out) override;
  std::uint64_t idle_ns() override;  // idle + iowait, counted in clock ticks (10 ms)
  std::uint64_t runnable_now() override;
  int cores() override;

  // Whether the per-thread delay can be read here.
  bool has_delays() const { return has_delays_; }
  // The calling thread's runqueue delay so far (ns), or kUnknown.
  static std::uint64_t own_delay_ns();

 private:
  static constexpr std::size_t kMaxThreads = 64;  // beyond that, threads go unwatched
  struct Watched {
    int fd = -1;
    std::uint64_t last = 0;
  };
  const bool has_delays_;
  long ticks_per_s_ = 0;  // of /proc/stat; 0: not readable
  // Known threads' ids, lock-free for enlist's common case.
  std::array<std::atomic<long>, kMaxThreads> tids_{};
  std::atomic<std::size_t> known_{0};
  std::mutex m_;  // adding a thread; reading the descriptors
  std::vector<Watched> watched_;
};

struct ContentionGuardOptions {
  bool enabled = true;
  // Contention: in a period, the threads that work for the backend waited
  // for a core this share of the period's elapsed time or more (judged on
  // the k-th most delayed thread, k half the helpers, at least 1: on 2
  // threads the worst one). On the 2-vCPU VM, periods of 10 ms on dense-64
  // and the flight: at most 13 % with free cores (wake-ups of the worker;
  // up to 39 % in the first period, the workers' start), 43-95 % with a
  // busy loop on the second core.
  double max_delay_share = 0.25;
  std::uint64_t period_ns = 10'000'000;  // decisions at batch boundaries, at least this far apart
  // Solo stretches: back to the parallel path once, over a window of at
  // least idle_window_ns, the machine's cores were idle for min_free_share
  // of the time of the cores the helpers would use. Without idle figures:
  // after first_solo_ns, doubling while contention lasts.
  std::uint64_t idle_window_ns = 50'000'000;  // /proc/stat counts in 10 ms ticks: +-20 %
  double min_free_share = 0.5;
  std::uint64_t first_solo_ns = 200'000'000;
  std::uint64_t max_solo_ns = 3'200'000'000;
};

// The policy, for an arena of 2 threads or more and no more threads than
// cores (else the guard stays out). Solo from the start when the runnable threads leave fewer
// free cores than half the helpers need (the least of 3 looks). On the
// parallel path: solo once two periods in a row show contention, or one
// with twice the limit, or the first after a solo stretch (a probe); the
// first period of a run (the workers' start) counts only with twice the
// limit. On the solo path: parallel again once a core is free: 3 periods in
// a row whose look finds the cores free, or an idle window (or, without
// either figure, after the stretch).
class ContentionGuard {
 public:
  // threads: the parallel path's (the tracking thread and its helpers).
  explicit ContentionGuard(int threads, const ContentionGuardOptions& options = {},
                           std::shared_ptr<ContentionSource> source = nullptr);

  // The tracking thread, at each batch boundary: may switch paths.
  void at_batch();
  bool solo() const { return solo_; }
  void enlist() {
    if (on_) source_->enlist();
  }
  std::uint64_t switches_to_solo() const { return to_solo_; }

 private:
  void enter_solo(std::uint64_t now);
  // Whether the threads running now (the least of `looks`) leave the free
  // cores half the helpers need: 1, 0, or -1 where unknown.
  int cores_free(int looks);
  void leave_solo();
  // The share of `elapsed` the k-th most delayed thread waited for a core.
  double delay_share(std::uint64_t elapsed);

  const ContentionGuardOptions options_;
  const double helpers_;    // threads - 1, at least 1
  const std::size_t rank_;  // k: delay_share judges the k-th most delayed thread
  std::shared_ptr<ContentionSource> source_;
  // Enabled, 2 threads or more, and no more than the machine's cores: an
  // arena larger than the machine is oversubscribed on purpose (tests of
  // other schedules), its threads wait for each other by design.
  const bool on_;
  std::vector<std::uint64_t> delays_;
  bool started_ = false, warming_ = true, solo_ = false, probing_ = false;
  int strikes_ = 0;     // contended parallel periods in a row
  int free_looks_ = 0;  // solo periods in a row whose look found the cores free
  std::uint64_t period_start_ = 0, solo_until_ = 0, solo_len_ = 0;
  std::uint64_t window_start_ = 0, window_idle_ = 0;  // the solo stretch's idle window
  std::uint64_t to_solo_ = 0;
};

}  // namespace pltrack
