#include "tbb/contention_guard.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#if defined(__linux__)
#include <fcntl.h>
#include <unistd.h>
#endif

namespace pltrack {
namespace {

#if defined(__linux__)
constexpr const char* kOwnSchedstat = "/proc/thread-self/schedstat";

// The second field of a schedstat line ("run_ns delay_ns slices"); false
// if the descriptor gives no such line.
bool read_delay(int fd, std::uint64_t& delay) {
  char buf[96];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return false;
  buf[n] = '\0';
  char* end = nullptr;
  std::strtoull(buf, &end, 10);
  if (end == buf) return false;
  const char* second = end;
  delay = std::strtoull(second, &end, 10);
  return end != second;
}

// /proc/stat, whole (its interrupt line makes it a few KB).
bool read_proc_stat(std::string& text) {
  const int fd = ::open("/proc/stat", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  text.clear();
  char buf[4096];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  return !text.empty();
}

// A system call each time (about 0.2 us here, once per helper task), not a
// thread_local: TBB's workers are detached threads that glibc gives the
// stacks (and static TLS) of exited ones, and ThreadSanitizer, blind to that
// hand-over inside the uninstrumented libtbb, reported a thread_local read on
// a worker as a race with an earlier worker's start (CI's TSan stage).
long own_tid() { return static_cast<long>(::gettid()); }
#endif

}  // namespace

SchedstatSource::SchedstatSource() : has_delays_(own_delay_ns() != kUnknown) {
#if defined(__linux__)
  ticks_per_s_ = std::max(0L, ::sysconf(_SC_CLK_TCK));
  if (idle_ns() == kUnknown) ticks_per_s_ = 0;
#endif
}

SchedstatSource::~SchedstatSource() {
#if defined(__linux__)
  for (const Watched& w : watched_) {
    if (w.fd >= 0) ::close(w.fd);
  }
#endif
}

std::uint64_t SchedstatSource::now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count());
}

std::uint64_t SchedstatSource::own_delay_ns() {
#if defined(__linux__)
  const int fd = ::open(kOwnSchedstat, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return kUnknown;
  std::uint64_t d = 0;
  const bool ok = read_delay(fd, d);
  ::close(fd);
  return ok ? d : kUnknown;
#else
  return kUnknown;
#endif
}

std::uint64_t SchedstatSource::idle_ns() {
#if defined(__linux__)
  if (ticks_per_s_ <= 0) return kUnknown;
  const int fd = ::open("/proc/stat", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return kUnknown;
  char buf[256];  // the first line: "cpu  user nice system idle iowait ..."
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (n <= 4) return kUnknown;
  buf[n] = '\0';
  if (buf[0] != 'c' || buf[1] != 'p' || buf[2] != 'u' || buf[3] != ' ') return kUnknown;
  char* p = buf + 4;
  std::uint64_t field[5] = {};
  for (std::uint64_t& f : field) {
    char* end = nullptr;
    f = std::strtoull(p, &end, 10);
    if (end == p) return kUnknown;
    p = end;
  }
  return (field[3] + field[4]) * (1'000'000'000ull / static_cast<std::uint64_t>(ticks_per_s_));
#else
  return kUnknown;
#endif
}

std::uint64_t SchedstatSource::runnable_now() {
#if defined(__linux__)
  std::string text;
  if (!read_proc_stat(text)) return kUnknown;
  const std::size_t at = text.find("\nprocs_running ");
  if (at == std::string::npos) return kUnknown;
  const char* p = text.c_str() + at + 15;
  char* end = nullptr;
  const std::uint64_t n = std::strtoull(p, &end, 10);
  return end == p ? kUnknown : n;
#else
  return kUnknown;
#endif
}

int SchedstatSource::cores() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

void SchedstatSource::enlist() {
#if defined(__linux__)
  if (!has_delays_) return;
  const long tid = own_tid();
  const auto known = [&] {
    const std::size_t n = known_.load(std::memory_order_acquire);
    for (std::size_t i = 0; i < n; ++i) {
      if (tids_[i].load(std::memory_order_relaxed) == tid) return true;
    }
    return false;
  };
  if (known()) return;
  const std::lock_guard<std::mutex> lock(m_);
  if (known() || watched_.size() == kMaxThreads) return;
  // Opened by the thread itself: /proc/thread-self names the calling thread,
  // and the descriptor keeps naming it when the tracking thread reads it.
  Watched w;
  w.fd = ::open(kOwnSchedstat, O_RDONLY | O_CLOEXEC);
  if (w.fd < 0) return;
  if (!read_delay(w.fd, w.last)) {
    ::close(w.fd);
    return;
  }
  watched_.push_back(w);
  tids_[watched_.size() - 1].store(tid, std::memory_order_relaxed);
  known_.store(watched_.size(), std::memory_order_release);
#endif
}

void SchedstatSource::delays_since_last(std::vector<std::uint64_t>& out) {
  out.clear();
#if defined(__linux__)
  const std::lock_guard<std::mutex> lock(m_);
  for (Watched& w : watched_) {
    if (w.fd < 0) continue;
    std::uint64_t d = 0;
    if (!read_delay(w.fd, d)) {  // the thread has exited
      ::close(w.fd);
      w.fd = -1;
      continue;
    }
    out.push_back(d - std::min(d, w.last));
    w.last = d;
  }
#endif
}

ContentionGuard::ContentionGuard(int threads, const ContentionGuardOptions& options, std::shared_ptr<ContentionSource> source)
    : options_(options),
      helpers_(std::max(1, threads - 1)),
      rank_(static_cast<std::size_t>(std::max(1, (threads - 1 + 1) / 2))),
      source_(source ? std::move(source) : std::make_shared<SchedstatSource>()),
      on_(options_.enabled && threads >= 2 && threads <= source_->cores()) {
  if (!on_) return;
  // Solo from the start if the threads running now (the least of 3 looks,
  // past a passing kernel thread) leave fewer free cores than half the
  // helpers need.
  if (cores_free(3) == 0) enter_solo(source_->now_ns());
}

int ContentionGuard::cores_free(int looks) {
  std::uint64_t others = ContentionSource::kUnknown;
  for (int look = 0; look < looks; ++look) {
    const std::uint64_t r = source_->runnable_now();
    if (r == ContentionSource::kUnknown) return -1;
    others = std::min(others, r - std::min<std::uint64_t>(r, 1));  // this thread not counted
  }
  const double free_cores = static_cast<double>(source_->cores()) - 1.0 - static_cast<double>(others);
  return free_cores >= options_.min_free_share * helpers_ ? 1 : 0;
}

double ContentionGuard::delay_share(std::uint64_t elapsed) {
  source_->delays_since_last(delays_);
  if (delays_.size() < rank_ || elapsed == 0) return 0.0;
  std::nth_element(delays_.begin(), delays_.begin() + static_cast<std::ptrdiff_t>(rank_ - 1), delays_.end(),
                   [](std::uint64_t a, std::uint64_t b) { return a > b; });
  return static_cast<double>(delays_[rank_ - 1]) / static_cast<double>(elapsed);
}

void ContentionGuard::enter_solo(std::uint64_t now) {
  solo_ = true;
  probing_ = false;
  strikes_ = 0;
  if (solo_len_ == 0) solo_len_ = options_.first_solo_ns;
  solo_until_ = now + solo_len_;
  solo_len_ = std::min(options_.max_solo_ns, 2 * solo_len_);
  window_start_ = now;
  window_idle_ = source_->idle_ns();
  free_looks_ = 0;
  ++to_solo_;
}

void ContentionGuard::leave_solo() {
  solo_ = false;
  probing_ = true;
}

void ContentionGuard::at_batch() {
  if (!on_) return;
  const std::uint64_t now = source_->now_ns();
  if (!started_) {
    source_->enlist();
    delay_share(0);  // the delays from here on
    period_start_ = now;
    started_ = true;
    return;
  }
  const std::uint64_t elapsed = now - period_start_;
  if (elapsed < options_.period_ns) return;
  const double share = delay_share(elapsed);
  period_start_ = now;
  if (solo_) {
    // Alone on its core the tracking thread's delay says nothing about the
    // other cores: the threads running beside it do (free in 3 periods in
    // a row: a thread that passed at the start costs 30 ms, not a window),
    // their idle time does, or else the stretch's end.
    if (cores_free(1) == 1) {
      if (++free_looks_ >= 3) {
        leave_solo();
        return;
      }
    } else {
      free_looks_ = 0;
    }
    if (window_idle_ == ContentionSource::kUnknown) {
      if (now >= solo_until_) leave_solo();
      return;
    }
    if (now - window_start_ < options_.idle_window_ns) return;
    const std::uint64_t idle = source_->idle_ns();
    if (idle != ContentionSource::kUnknown && idle >= window_idle_ &&
        static_cast<double>(idle - window_idle_) >=
            options_.min_free_share * helpers_ * static_cast<double>(now - window_start_)) {
      leave_solo();
      return;
    }
    window_start_ = now;
    window_idle_ = idle;
    return;
  }
  if (warming_) {  // the first period holds the workers' start
    warming_ = false;
    if (share < 2 * options_.max_delay_share) return;
  }
  if (share < options_.max_delay_share) {
    strikes_ = 0;
    probing_ = false;
    solo_len_ = options_.first_solo_ns;
    return;
  }
  // A probe or a delay of twice the limit decides at once; otherwise a
  // second period in a row must confirm (a kernel thread can take a core
  // for a few ms once).
  if (!probing_ && share < 2 * options_.max_delay_share && ++strikes_ < 2) return;
  enter_solo(now);
}

}  // namespace pltrack
