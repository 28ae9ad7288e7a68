// The oneTBB backend: the per-event work in parallel on every core, the
// sequential commit through the shared TrackerCore, as the opencl backend
// splits it (docs/tbb.md). Filter verdicts come from one SaeFilter pass per
// batch (below 8 threads; the pipeline runs it beside the tracking) or from
// TileFilter (exact by construction); match verdicts of a microbatch come
// from helper tasks against a frozen MatchGrid, while the calling thread
// commits the events in stream order and completes each verdict with the
// objects created after the grid was built; the ticks' per-line work runs
// on the arena through parallel_loop(). Results never depend on the schedule.
// With one thread nothing can run beside the commit: the backend runs the
// reference's path (ReferenceBackend) on the calling thread, so that it is
// never slower than the reference (the same bytes either way).
#pragma once

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "reference/match_index.hpp"
#include "reference/reference_backend.hpp"
#include "tbb/contention_guard.hpp"
#include "tbb/match_grid.hpp"
#include "tbb/tile_filter.hpp"
#include "tracker/backend.hpp"
#include "tracker/sae_filter.hpp"

namespace pltrack {

struct TbbOptions {
  int threads = 0;            // task arena size; 0: every hardware thread
  // The filter runs on tiles in parallel (TileFilter) with at least this
  // many threads, else as one SaeFilter pass over each batch (about a
  // third of the tiles' CPU time; the pipeline overlaps it with tracking).
  int tile_filter_min_threads = 8;
  int tile_px = 32;           // filter tiles
  int cell_px = 16;           // match grid cells
  // The design (docs/tbb.md, "Three designs"): how much work goes to other
  // threads, and how often they hand results over. The defaults are the
  // medium design; coarse() and fine() give the other two.
  //
  // Match chunks: a microbatch of helper_min_events or more is cut into
  // chunks_per_thread chunks per thread, each of min_chunk .. chunk events;
  // the committer matches the first, helper threads the others (claimed in
  // order), and a helper publishes its verdicts every publish_every events
  // (rounded up to 64). Smaller microbatches the committer matches alone.
  std::size_t chunk = std::size_t{1} << 30;
  std::size_t min_chunk = 1;
  std::size_t chunks_per_thread = 2;
  std::size_t publish_every = 512;
  std::size_t helper_min_events = 2048;
  // Objects created since the grid was built that the commit tests one by
  // one; beyond this the next microbatch rebuilds the grid.
  std::size_t max_new_objects = 32;
  // The ticks' per-line work goes to the arena from this much work on
  // (ParallelLoop::min_work; 0: always), cut into loop_blocks_per_thread
  // blocks of lines per thread.
  std::uint64_t loop_min_work = 4096;
  std::size_t loop_blocks_per_thread = 1;
  // With its ring of batches full, the worker that decodes and filters
  // ahead (tbb/feed.cpp) keeps looking for a window to help, a pause
  // between looks, until this many looks in a row found none (about 0.1 ms;
  // each window it helps starts the count again), instead of going back to
  // the arena at once: asleep there it came 15 us into the ticks' per-line
  // loops on average, a third of a loop. 0: back at once.
  std::size_t linger_polls = 2048;
  // A trickle: after a batch of fewer events than this (a live input at a
  // low rate), the calling thread reads and filters the next batch itself
  // instead of waking a worker to do it ahead: the worker's spin after so
  // small a task cost 20 times the reference's CPU at 10,000 events/s
  // (docs/tbb.md, "A trickle"). 0: always ahead.
  std::size_t trickle_events = 2048;
  // A busy core: while the OS keeps one of the backend's threads waiting
  // for a core, the backend runs solo, the reference's work on the calling
  // thread (tbb/contention_guard.hpp). The source: null, the OS's figures.
  ContentionGuardOptions guard{};
  std::shared_ptr<ContentionSource> contention_source{};

  // Coarse: the only hand-over is one per read chunk (decoded and filtered
  // ahead); every microbatch and tick on the calling thread.
  static TbbOptions coarse(int threads = 0) {
    TbbOptions o;
    o.threads = threads;
    o.helper_min_events = static_cast<std::size_t>(-1);
    o.loop_min_work = static_cast<std::uint64_t>(-1);
    o.linger_polls = 0;
    return o;
  }
  // Fine (the default until 2026-12-24): helpers from microbatches of 1024
  // events, about 8 chunks of 64-1024 events per thread published every 64
  // events, ticks' loops in 4 blocks per thread.
  static TbbOptions fine(int threads = 0) {
    TbbOptions o;
    o.threads = threads;
    o.chunk = 1024;
    o.min_chunk = 64;
    o.chunks_per_thread = 8;
    o.publish_every = 64;
    o.helper_min_events = 1024;
    o.loop_blocks_per_thread = 4;
    return o;
  }
  // By name: "coarse", "medium" (the defaults) or "fine"; throws
  // std::invalid_argument for another.
  static TbbOptions design(const std::string& name, int threads = 0);
};

struct TbbCounters {
  std::uint64_t grid_builds = 0;
  std::uint64_t match_chunks = 0;
  std::uint64_t events_by_committer = 0;  // matched by the committer itself: schedule-dependent, not in the summary
  std::uint64_t new_object_tests = 0;
  // Hand-overs between threads the design asks for: read chunks decoded and
  // filtered ahead, match windows and per-line loops shared with helpers
  // (each is one wake-up and one wait; independent of the schedule; in a
  // solo stretch the calling thread does that work itself).
  std::uint64_t handoffs = 0;
  // Batches tracked solo (ContentionGuard): 0 on free cores. Where it is
  // not 0, the figures of the parallel path's work (grid builds, match
  // chunks, new-object tests) depend on where the guard switched.
  std::uint64_t solo_batches = 0;
  // Batches the feed read and filtered on the calling thread after a small
  // one (TbbOptions::trickle_events): on a file only the end, on a live
  // input as many as its rate and timing give.
  std::uint64_t trickle_batches = 0;
};

class TbbBackend final : public Backend {
 public:
  TbbBackend(SensorSize sensor, const Params& params, const TbbOptions& options = {});
  ~TbbBackend() override;

  std::string name() const override { return "tbb"; }
  void prepare(const EventBatch& events) override;
  void process(const EventBatch& events, std::size_t begin, std::size_t end, TrackerCore& core) override;
  std::vector<BackendFigure> figures() const override;
  // The ticks' per-line work runs on the arena too (parallel_for, isolated).
  ParallelLoop* parallel_loop() override { return serial_ ? nullptr : &loop_; }
  // Decoding and filtering run ahead of the tracking (tbb/feed.hpp).
  void feed(BatchSource& source, std::size_t read_size, const TrackBatch& track) override;

  int threads() const { return threads_; }
  oneapi::tbb::task_arena& arena() { return arena_; }
  const TbbCounters& counters() const { return counters_; }

  // For a driver that filters ahead (tbb/feed.hpp): filter_ahead() may run
  // concurrently with process() (the filter's state is its own); the next
  // prepare() then takes `pass` instead of filtering. Batches must reach
  // filter_ahead() in stream order, each exactly once.
  void filter_ahead(const EventBatch& events, std::vector<std::uint8_t>& pass);
  // Helps the window open now, if any (a match window or the ticks' loop);
  // true if one was open. filter_ahead calls it between two slices of its
  // batch, the driver while its ring is full: the worker that filters
  // ahead is the one that would help, and a microbatch waiting for its
  // matching (or a tick waiting for its per-line work) is needed now, the
  // filtered batch only later.
  bool help_open_window();
  std::size_t linger_polls() const { return options_.linger_polls; }
  std::size_t trickle_events() const { return options_.trickle_events; }
  void count_trickle_batch() { ++counters_.trickle_batches; }
  // The solo path (ContentionGuard): decided at each prepare().
  bool solo() const { return guard_.solo(); }
  // The calling thread works for the backend (a task on a worker).
  void enlist() { guard_.enlist(); }
  // The feed's batches: each is a hand-over of the design (read and
  // filtered ahead; while solo, read on the calling thread instead), and
  // `pass` its verdicts where it was filtered ahead.
  void count_batch_handoff() { ++counters_.handoffs; }
  void use_verdicts(std::vector<std::uint8_t>* pass) { ahead_ = pass; }

 private:
  struct Chunk;
  // The matching of the microbatch process() is at: chunks a helper may claim.
  struct Window {
    const EventBatch* events = nullptr;
    std::size_t chunks = 0;
    std::atomic<std::size_t> next{0};  // helpers claim chunks from the front, counting here
    std::atomic<bool> stop{false};
    std::size_t back = 0;  // the committer's: chunks [back, chunks) it has claimed from the back
  };
  // The ticks' per-line loop in progress (Loop::run): blocks of lines to claim.
  struct LoopWindow {
    const ParallelLoop::Body* body = nullptr;
    std::size_t n = 0, block = 1, blocks = 0;
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};  // a body failed, or the loop is done
    std::mutex m;
    std::exception_ptr error;  // the first body's exception, rethrown by run()
  };
  // A helper's loop over one window: claims and matches chunks until none is left.
  void help(Window& w);
  // The same for a loop window: claims blocks of lines and runs the body on them.
  static void help_loop(LoopWindow& w);
  // Opens a window for help_open_window(), runs `work` (which helps too),
  // then closes it: on return no helper is in the window or can enter it.
  template <class T, class Work>
  void with_open(std::atomic<T*>& slot, T& window, Work&& work);
  // The calling thread's part of a window (`own`) beside `helpers` tasks
  // running help(window) on the arena, with the window open to the worker
  // filtering ahead; returns when no helper is in it. T has `stop`, set
  // once `own` is done (or threw): helpers still looking for work find none.
  template <class T, class Help, class Own>
  void share(std::atomic<T*>& slot, T& window, std::size_t helpers, Help&& help, Own&& own);
  class Loop final : public ParallelLoop {
   public:
    explicit Loop(TbbBackend& owner) : owner_(owner) {}
    int slots() const override { return owner_.threads_; }
    std::uint64_t min_work() const override { return owner_.options_.loop_min_work; }
    void run(std::size_t n, const Body& body) override;

   private:
    TbbBackend& owner_;
  };
  std::size_t chunk_size(std::size_t n) const;  // match chunks of a microbatch of n events
  std::size_t nchunks_for(std::size_t n) const;
  void sync_grid(const TrackerCore& core, Micros t_first);
  void match_chunk(const EventBatch& ev, Chunk& c) const;
  // by_worker: a worker claimed the chunk (its published verdicts are used).
  // w: the window, whose unclaimed chunks the committer matches from the
  // back while a helper's chunk is not ready.
  void commit_chunk(const EventBatch& ev, Chunk& c, bool by_worker, Window& w, TrackerCore& core);
  // Claims and matches the last unclaimed chunk of w; false if there is none.
  bool match_from_back(Window& w);
  MatchVerdict complete(const TrackerCore& core, const Event& e, const SnapVerdict& sv);
  void sync_fresh(const TrackerCore& core);

  const Params params_;
  const TbbOptions options_;
  const int threads_;
  // More threads than the hardware has (tests of other schedules): the
  // worker pool must grow to fill the arena.
  std::optional<oneapi::tbb::global_control> pool_;
  oneapi::tbb::task_arena arena_;
  std::optional<ReferenceBackend> serial_;  // one thread: the reference's path
  std::optional<TileFilter> tiles_;  // with tile_filter_min_threads or more
  std::optional<SaeFilter> sae_;     // else
  Loop loop_{*this};
  MatchGrid grid_;
  ContentionGuard guard_;
  MatchIndex solo_index_;  // the solo path's match step: the reference's
  std::vector<int> solo_matches_;
  bool have_grid_ = false;
  std::uint64_t grid_epoch_ = 0;
  std::vector<std::uint8_t> own_pass_;
  std::vector<std::uint8_t>* ahead_ = nullptr;
  const std::vector<std::uint8_t>* pass_ = nullptr;  // the current batch's verdicts
  bool lazy_ = false;  // own_pass_ is filled microbatch by microbatch, in process()
  std::vector<std::unique_ptr<Chunk>> chunks_;
  // The window open for help_open_window(), and how many threads are in it:
  // process() closes it (nullptr) and waits for that count to reach 0 before
  // it reuses the chunks.
  std::atomic<Window*> open_window_{nullptr};
  std::atomic<LoopWindow*> open_loop_{nullptr};
  std::atomic<int> helping_{0};
  std::vector<int> cluster_list_, overflow_list_;
  std::vector<std::uint32_t> passed_;  // commit_chunk's scratch (for_each_passed)
  // Objects created since the grid was built, listed by the cells of their
  // regions in ascending index order: complete() tests those of the event's
  // cell only (the committer's cost no longer grows with every new object).
  struct Fresh {
    std::vector<std::vector<std::int32_t>> lines, clusters;  // by cell
    // By cell: kLines when its lines list is not empty, kClusters when its
    // clusters list is not: one byte per cell stays in the L1 cache, the
    // lists' headers (48 bytes per cell) did not, and most cells have none.
    std::vector<std::uint8_t> listed;
    static constexpr std::uint8_t kLines = 1, kClusters = 2;
    std::vector<std::uint32_t> touched;                      // cells to clear at the next build
    std::size_t lines_seen = 0, clusters_seen = 0;           // core's objects listed so far
    std::vector<std::uint32_t> cells;                        // scratch
  };
  Fresh fresh_;
  TbbCounters counters_;
};

}  // namespace pltrack
