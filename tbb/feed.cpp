#include "tbb/feed.hpp"

#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <vector>

#include "tbb/handoff.hpp"

namespace pltrack {
namespace {

// A spin-wait hint to the core (the other hardware thread of the core, or
// the power management, gets the cycles); nothing where none is known.
inline void cpu_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// One batch in flight: decoded and filtered ahead, or being tracked.
struct Slot {
  EventBatch events;
  std::vector<std::uint8_t> pass;
  bool filtered = false;       // pass holds the batch's verdicts; else the tracker filters it
  bool last = false;           // the reader had nothing more (events empty)
  std::exception_ptr error;    // the reader's or the filter's, at this batch
};

// Batches decoded and filtered ahead of the tracker, plus the one it tracks.
constexpr std::size_t kSlots = 4;

// The producer side: decoding and filtering, batch after batch, in a ring of
// slots. Whoever holds `producing` (a task on a worker, or the tracking
// thread itself when no worker has come) fills the next free slot; it never
// waits for a slot, so a worker that finds none free goes back to the arena,
// where it can match chunks or run the checks' per-line work for the tracker.
class Ahead {
 public:
  Ahead(BatchSource& reader, TbbBackend& backend, std::size_t read_size)
      : reader_(reader), backend_(backend), read_size_(read_size), slots_(kSlots) {}

  // Produces up to `limit` batches while a slot is free; false if another
  // thread is producing. filter false (the tracking thread's batch when it
  // runs solo): the batch is only read; the tracker filters it microbatch
  // by microbatch, as the reference does, while the events are in cache.
  // A batch read unfiltered is tracked (so filtered) before any later one
  // is read: the tracking thread starts no producer after it until then.
  bool produce(std::size_t limit = kSlots, bool filter = true) {
    {
      std::lock_guard<std::mutex> lock(m_);
      if (producing_) return false;
      producing_ = true;
    }
    for (std::size_t made = 0;; ++made) {
      Slot* s = nullptr;
      for (bool lingered = false;; lingered = true) {
        {
          std::lock_guard<std::mutex> lock(m_);
          const bool full = produced_ >= released_ + kSlots;
          if (made == limit || done_ || stop_ || (paused_ && limit > 1) || (full && (lingered || limit == 1))) {
            producing_ = false;
            ready_.notify_all();
            return true;
          }
          if (!full) {
            s = &slots_[produced_ % kSlots];
            break;
          }
        }
        linger();
      }
      // Outside the lock: the slot is this thread's until it is published.
      s->error = nullptr;
      s->last = false;
      s->filtered = false;
      try {
        s->last = !reader_.next_batch(s->events, read_size_);
        if (filter && !s->last && !s->events.empty()) {
          backend_.filter_ahead(s->events, s->pass);
          s->filtered = true;
        }
      } catch (...) {
        s->error = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(m_);
        ++produced_;
        if (s->last || s->error) done_ = true;  // nothing is read after the end or an error
      }
      ready_.notify_all();
    }
  }

  // The next batch in stream order, once decoded (and filtered, if it was
  // read ahead). If nobody is producing (the producer task has not started
  // yet, or it stopped at a full ring), this thread decodes that one batch
  // itself (and filters it unless `solo`) and starts a producer for the
  // rest; else it waits for the producer.
  Slot& next(const std::function<void()>& start_producer, bool solo = false) {
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(m_);
        if (produced_ > released_) return slots_[released_ % kSlots];
        if (producing_) {
          ready_.wait(lock, [&] { return produced_ > released_ || !producing_; });
          continue;
        }
      }
      produce(1, !solo);
      start_producer();
    }
  }

  // The batch next() returned is done with: its slot is free again. Returns
  // whether a producer should be started (none is running, and there is
  // more to read).
  bool release() {
    std::lock_guard<std::mutex> lock(m_);
    ++released_;
    released_hint_.store(released_, std::memory_order_relaxed);
    return !producing_ && !done_ && !stop_;
  }

  // Solo (ContentionGuard): a running producer returns after its batch in
  // hand, so that no worker competes for a core with the tracking thread.
  void pause(bool paused) {
    std::lock_guard<std::mutex> lock(m_);
    paused_ = paused;
    stopping_.store(stop_ || paused_, std::memory_order_relaxed);
  }

  void stop() {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
    stopping_.store(true, std::memory_order_relaxed);
  }

 private:
  BatchSource& reader_;
  TbbBackend& backend_;
  const std::size_t read_size_;
  std::vector<Slot> slots_;
  std::mutex m_;
  std::condition_variable ready_;
  bool producing_ = false, done_ = false, stop_ = false, paused_ = false;
  std::size_t produced_ = 0;  // batches published; slot produced_ % kSlots is filled next
  std::size_t released_ = 0;  // batches done with; slot released_ % kSlots is tracked next
  // Read without the lock while lingering: released_, and stop_ || paused_.
  std::atomic<std::size_t> released_hint_{0};
  std::atomic<bool> stopping_{false};

  // The ring is full: helps windows the tracker opens (the ticks' per-line
  // loops, match windows) until a slot is free or backend_.linger_polls()
  // looks in a row found nothing; a worker asleep in the arena came late.
  void linger() {
    std::size_t produced = 0;
    {
      std::lock_guard<std::mutex> lock(m_);
      produced = produced_;
    }
    for (std::size_t idle = 0; idle < backend_.linger_polls();) {
      if (produced < released_hint_.load(std::memory_order_relaxed) + kSlots ||
          stopping_.load(std::memory_order_relaxed)) {
        return;
      }
      if (backend_.help_open_window()) {
        idle = 0;
      } else {
        ++idle;
        cpu_pause();
      }
    }
  }
};

}  // namespace

void feed_pipelined(BatchSource& reader, TbbBackend& backend, std::size_t read_size, const Backend::TrackBatch& push) {
  // The tracking stays on the calling thread, so the tracker's state (lines,
  // their events and sums, the match grid) stays in that core's caches: a
  // oneTBB pipeline ran its serial tracking stage on whichever thread came,
  // and the state moving between cores cost 30 % more CPU than the
  // reference on a sparse flight. Decoding and filtering run ahead on a
  // worker, as before.
  Ahead ahead(reader, backend, read_size);
  const auto track = [&](Slot& s) {
    if (s.error) std::rethrow_exception(s.error);
    if (s.last) return false;
    if (!s.events.empty()) {  // the tracker would not take the verdicts of an empty batch
      backend.count_batch_handoff();
      if (s.filtered) backend.use_verdicts(&s.pass);
      push(s.events);
    } else if (s.events.time_floor != kNever) {
      push(s.events);  // only a time (io::ReaderOptions::time_markers): the ticks up to it
    }
    return true;
  };
  if (backend.threads() < 2) {  // nobody to run ahead: one batch at a time, in order
    const std::function<void()> none = [] {};
    for (;;) {
      Slot& s = ahead.next(none);
      const bool more = track(s);
      ahead.release();
      if (!more) return;
    }
  }
  const auto run = [&] {
    handoff::begin_task();
    oneapi::tbb::task_group producers;
    const std::function<void()> start = [&] {
      // Built before publish(), started after it (as TbbBackend::share).
      oneapi::tbb::task_handle producer = producers.defer([&] {
        const handoff::TaskScope task;
        backend.enlist();
        ahead.produce();
      });
      handoff::publish();
      producers.run(std::move(producer));
    };
    // After a small batch (a trickle) no worker is woken: the next batch is
    // read and filtered here (Ahead::next does it when nobody produces).
    bool trickle = false;
    // Solo (ContentionGuard: the cores are not free), the same: the worker
    // would wait for a core, and the tracking for the worker.
    const std::function<void()> start_unless_trickle = [&] {
      if (!trickle && !backend.solo()) start();
    };
    try {
      if (!backend.solo()) start();
      for (;;) {
        Slot& s = ahead.next(start_unless_trickle, backend.solo());
        const std::size_t events = s.events.size();
        const bool more = track(s);
        if (!more) break;
        trickle = events < backend.trickle_events();
        if (trickle) backend.count_trickle_batch();
        ahead.pause(backend.solo());
        if (ahead.release() && !trickle && !backend.solo()) start();
      }
    } catch (...) {
      ahead.stop();
      producers.wait();
      handoff::joined();
      handoff::end_task();
      throw;
    }
    producers.wait();
    handoff::joined();
    handoff::end_task();
  };
  handoff::publish();
  const handoff::JoinAtExit joined;  // also when the tracking's exception comes back
  backend.arena().execute(run);
}

void TbbBackend::feed(BatchSource& source, std::size_t read_size, const TrackBatch& track) {
  if (serial_) {  // one thread: nothing to pipeline with
    Backend::feed(source, read_size, track);
    return;
  }
  feed_pipelined(source, *this, read_size, track);
}

}  // namespace pltrack
