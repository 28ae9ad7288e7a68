#include "tbb/tbb_backend.hpp"

#include <oneapi/tbb/info.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "tbb/handoff.hpp"
#include "tbb/verdict_code.hpp"
#include "tracker/passed_events.hpp"

namespace pltrack {
namespace {

int resolve_threads(int requested) {
  return requested > 0 ? requested : std::max(1, oneapi::tbb::info::default_concurrency());
}

}  // namespace

// One match task's events and results. A worker publishes its verdicts in
// stream order through `ready` (release), so the committer can use the
// prefix that is done and match the rest itself instead of waiting for a
// thread the OS may have descheduled; `overtaken` then tells the worker to stop.
// The verdicts are packed into 2 bytes each (tbb/verdict_code.hpp): the committer
// reads them from the other core's cache, and with the 36-byte SnapVerdict
// those transfers cost about as much as matching the events itself did.
struct TbbBackend::Chunk {
  std::size_t begin = 0, end = 0;
  std::vector<VerdictCode> codes;  // by event, valid for passed events below `ready`
  std::atomic<bool> claimed{false};
  bool claim() { return !claimed.exchange(true, std::memory_order_relaxed); }
  std::atomic<bool> overtaken{false};
  std::atomic<std::size_t> ready{0};  // verdicts [0, ready) are written
};

namespace {

// Events between two publications of a worker's progress.
constexpr std::size_t kPublishEvery = 64;

// Events filtered ahead between two looks for a window to help (about 10 us).
constexpr std::size_t kFilterSlice = 1024;

}  // namespace

TbbOptions TbbOptions::design(const std::string& name, int threads) {
  if (name == "coarse") return coarse(threads);
  if (name == "fine") return fine(threads);
  if (name != "medium") throw std::invalid_argument("unknown tbb design \"" + name + "\" (coarse, medium or fine)");
  TbbOptions o;
  o.threads = threads;
  return o;
}

TbbBackend::TbbBackend(SensorSize sensor, const Params& params, const TbbOptions& options)
    : params_(params),
      options_(options),
      threads_(resolve_threads(options.threads)),
      pool_(threads_ > oneapi::tbb::info::default_concurrency()
                ? std::optional<oneapi::tbb::global_control>(std::in_place,
                                                             oneapi::tbb::global_control::max_allowed_parallelism,
                                                             static_cast<std::size_t>(threads_))
                : std::nullopt),
      arena_(threads_),
      grid_(sensor, params, options.cell_px),
      guard_(threads_, options.guard, options.contention_source),
      solo_index_(sensor) {
  params_.validate();
  fresh_.lines.resize(grid_.cells());
  fresh_.clusters.resize(grid_.cells());
  fresh_.listed.assign(grid_.cells(), 0);
  if (options_.chunk == 0) throw std::invalid_argument("TbbBackend: chunk must be >= 1");
  if (threads_ == 1) {
    serial_.emplace(sensor, params_);
  } else if (threads_ >= options_.tile_filter_min_threads) {
    tiles_.emplace(sensor, params, options.tile_px);
  } else {
    sae_.emplace(sensor, params);
  }
}

TbbBackend::~TbbBackend() = default;

void TbbBackend::prepare(const EventBatch& events) {
  if (serial_) return;  // the reference filters per microbatch
  guard_.at_batch();
  if (guard_.solo()) ++counters_.solo_batches;
  lazy_ = false;
  if (ahead_ != nullptr) {
    if (ahead_->size() != events.size()) throw std::logic_error("TbbBackend: verdicts filtered ahead for another batch");
    pass_ = ahead_;
    ahead_ = nullptr;
    return;
  }
  pass_ = &own_pass_;
  if (sae_) {  // filtered microbatch by microbatch in process(), as the reference does, while the events are in cache
    own_pass_.resize(events.size());
    lazy_ = true;
    return;
  }
  filter_ahead(events, own_pass_);
}

void TbbBackend::filter_ahead(const EventBatch& events, std::vector<std::uint8_t>& pass) {
  if (sae_) {  // one pass on this thread (in the pipeline: a stage of its own)
    const std::size_t n = events.size();
    pass.resize(n);
    for (std::size_t from = 0; from < n; from += kFilterSlice) {
      const std::size_t to = std::min(n, from + kFilterSlice);
      for (std::size_t i = from; i < to; ++i) pass[i] = sae_->process(events[i]) ? 1 : 0;
      help_open_window();
    }
    return;
  }
  const auto run = [&] {  // may run on another thread of the arena
    handoff::begin_task();
    tiles_->run(events, pass);
    handoff::end_task();
  };
  handoff::publish();
  arena_.execute(run);
  handoff::joined();
}

template <class T, class Work>
void TbbBackend::with_open(std::atomic<T*>& slot, T& window, Work&& work) {
  slot.store(&window, std::memory_order_seq_cst);
  const auto close = [&] {
    slot.store(nullptr, std::memory_order_seq_cst);
    while (helping_.load(std::memory_order_seq_cst) != 0) std::this_thread::yield();
  };
  try {
    work();
  } catch (...) {
    close();
    throw;
  }
  close();
}

template <class T, class Help, class Own>
void TbbBackend::share(std::atomic<T*>& slot, T& window, std::size_t helpers, Help&& help, Own&& own) {
  const auto all = [&] {
    handoff::begin_task();
    // Isolated: while it waits for the helpers, this thread takes no other
    // work (a pipeline stage) that would hold up the tracking.
    oneapi::tbb::this_task_arena::isolate([&] {
      oneapi::tbb::task_group tasks;
      try {
        with_open(slot, window, [&] {
          // The helpers' tasks are built (their closures written into
          // oneTBB's task objects) before publish(), and started after it:
          // a closure written after the last publish() is a write the
          // helper's begin_task() does not order before its reads
          // (tbb/handoff.hpp), and TSan reported it as a race.
          std::vector<oneapi::tbb::task_handle> started;
          started.reserve(helpers);
          for (std::size_t h = 0; h < helpers; ++h) {
            started.push_back(tasks.defer([&] {
              handoff::begin_task();
              enlist();
              help(window);
              handoff::end_task();
            }));
          }
          handoff::publish();
          for (oneapi::tbb::task_handle& t : started) tasks.run(std::move(t));
          own();
          window.stop.store(true, std::memory_order_relaxed);
        });
      } catch (...) {
        window.stop.store(true, std::memory_order_relaxed);
        tasks.wait();
        throw;
      }
      tasks.wait();
    });
    handoff::joined();
    handoff::end_task();
  };
  handoff::publish();
  arena_.execute(all);
  handoff::joined();
}

void TbbBackend::help_loop(LoopWindow& w) {
  const int slot = oneapi::tbb::this_task_arena::current_thread_index();
  for (std::size_t b; !w.stop.load(std::memory_order_relaxed) && (b = w.next.fetch_add(1, std::memory_order_relaxed)) < w.blocks;) {
    try {
      (*w.body)(slot, b * w.block, std::min(w.n, (b + 1) * w.block));
    } catch (...) {
      const std::lock_guard<std::mutex> lock(w.m);
      if (!w.error) w.error = std::current_exception();
      w.stop.store(true, std::memory_order_relaxed);
    }
  }
}

void TbbBackend::Loop::run(std::size_t n, const Body& body) {
  // Blocks of lines claimed from a counter, by this thread, by a task per
  // other thread of the arena (one that waits there takes it), and by the
  // worker filtering ahead, between its slices (help_open_window): a
  // parallel_for's iterations would wait until that worker's batch is done.
  // Bodies get their thread's arena index as slot (distinct at any time).
  if (n == 0) return;
  const std::size_t per = std::max<std::size_t>(1, owner_.options_.loop_blocks_per_thread) * static_cast<std::size_t>(owner_.threads_);
  LoopWindow w;
  w.body = &body;
  w.n = n;
  w.block = std::max<std::size_t>(1, n / per);
  w.blocks = (n + w.block - 1) / w.block;
  const std::size_t helpers = std::min<std::size_t>(static_cast<std::size_t>(owner_.threads_ - 1), w.blocks - 1);
  const auto help = [](LoopWindow& lw) { help_loop(lw); };
  ++owner_.counters_.handoffs;
  if (owner_.solo()) {  // the cores are not free: every line here, in order (no body runs beside it)
    body(0, 0, n);
    return;
  }
  owner_.share(owner_.open_loop_, w, helpers, help, [&] { help_loop(w); });
  if (w.error) std::rethrow_exception(w.error);
}

void TbbBackend::sync_grid(const TrackerCore& core, Micros t_first) {
  // Within a tick interval objects are only appended (ticks compact and
  // refit), so the grid stays valid for the objects it holds.
  if (have_grid_ && core.snapshot_epoch() == grid_epoch_) {
    const std::size_t fresh = (core.lines().size() - grid_.lines()) + (core.clusters().size() - grid_.clusters());
    if (fresh <= options_.max_new_objects) return;
  }
  // Every later event of this interval is at or after t_first and before the next tick.
  grid_.build(core, t_first, core.next_tick() - 1);
  for (const std::uint32_t c : fresh_.touched) {
    fresh_.lines[c].clear();
    fresh_.clusters[c].clear();
    fresh_.listed[c] = 0;
  }
  fresh_.touched.clear();
  fresh_.lines_seen = grid_.lines();
  fresh_.clusters_seen = grid_.clusters();
  have_grid_ = true;
  grid_epoch_ = core.snapshot_epoch();
  ++counters_.grid_builds;
}

void TbbBackend::match_chunk(const EventBatch& ev, Chunk& c) const {
  const std::uint8_t* pass = pass_->data();
  // Publication costs the committer a cache line from this core: every
  // publish_every events (the default 64: with each piece), or once at the end.
  const std::size_t every = std::max<std::size_t>(options_.publish_every, 1);
  std::size_t publish_at = every > c.end - c.begin ? c.end : c.begin + every;
  for (std::size_t from = c.begin; from < c.end; from += kPublishEvery) {
    const std::size_t to = std::min(c.end, from + kPublishEvery);
    // The passed events of the piece listed first, without a branch (a
    // third or more fail the filter, in no pattern), then matched.
    std::uint32_t listed[kPublishEvery];
    std::size_t n = 0;
    for (std::size_t i = from; i < to; ++i) {
      listed[n] = static_cast<std::uint32_t>(i - c.begin);
      n += pass[i] != 0;
    }
    for (std::size_t j = 0; j < n; ++j) {
      SnapVerdict v;
      grid_.match(ev[c.begin + listed[j]], v);
      c.codes[listed[j]] = VerdictCodes::pack(v);
    }
    if (to >= publish_at) {
      c.ready.store(to - c.begin, std::memory_order_release);
      publish_at = every > c.end - to ? c.end : to + every;
    }
    if (c.overtaken.load(std::memory_order_relaxed)) return;
  }
}

// Helpers take chunks from the front, just ahead of the committer; a chunk
// already claimed (by the committer, which got there first, or from the
// back, see commit_chunk) is skipped.
void TbbBackend::help(Window& w) {
  for (std::size_t k; !w.stop.load(std::memory_order_relaxed) && (k = w.next.fetch_add(1, std::memory_order_relaxed)) < w.chunks;) {
    Chunk& c = *chunks_[k];
    if (c.claim()) match_chunk(*w.events, c);
  }
}

bool TbbBackend::match_from_back(Window& w) {
  if (w.back == 0) return false;
  Chunk& c = *chunks_[w.back - 1];
  if (!c.claim()) {  // a helper got there: every chunk before it is claimed or taken in order
    w.back = 0;
    return false;
  }
  --w.back;
  match_chunk(*w.events, c);
  return true;
}

bool TbbBackend::help_open_window() {
  // The common case: nothing open, two loads.
  if (open_window_.load(std::memory_order_relaxed) == nullptr && open_loop_.load(std::memory_order_relaxed) == nullptr) {
    return false;
  }
  // Counted in before a window is read: with_open closes the window, then
  // waits for the count, so a window read here is still open (seq_cst on
  // both sides: one of the two sees the other's store).
  helping_.fetch_add(1, std::memory_order_seq_cst);
  if (Window* w = open_window_.load(std::memory_order_seq_cst)) help(*w);
  if (LoopWindow* l = open_loop_.load(std::memory_order_seq_cst)) help_loop(*l);
  helping_.fetch_sub(1, std::memory_order_seq_cst);
  return true;
}

void TbbBackend::sync_fresh(const TrackerCore& core) {
  const auto list = [&](std::vector<std::vector<std::int32_t>>& by_cell, std::uint8_t kind, std::size_t j) {
    for (const std::uint32_t c : fresh_.cells) {
      by_cell[c].push_back(static_cast<std::int32_t>(j));
      fresh_.listed[c] |= kind;
      fresh_.touched.push_back(c);
    }
    fresh_.cells.clear();
  };
  for (; fresh_.lines_seen < core.lines().size(); ++fresh_.lines_seen) {
    grid_.line_cells(core.lines()[fresh_.lines_seen].geom, fresh_.cells);
    list(fresh_.lines, Fresh::kLines, fresh_.lines_seen);
  }
  for (; fresh_.clusters_seen < core.clusters().size(); ++fresh_.clusters_seen) {
    grid_.cluster_cells(core.clusters()[fresh_.clusters_seen].geom, fresh_.cells);
    list(fresh_.clusters, Fresh::kClusters, fresh_.clusters_seen);
  }
}

MatchVerdict TbbBackend::complete(const TrackerCore& core, const Event& e, const SnapVerdict& sv) {
  // What match_event would give on the current state: the grid's lines in
  // index order, then the lines created after it; when no line matches, its
  // clusters that are still alive, then the clusters created after it. Of
  // those created after it, only the ones listed in the event's cell can
  // match (their regions are the copy's), in ascending order.
  MatchVerdict v;
  v.line_matches = sv.line_matches;
  v.line = sv.line;
  const double ex = e.x, ey = e.y;
  const auto& lines = core.lines();
  sync_fresh(core);
  const std::size_t cell = grid_.cell(e);
  const std::uint8_t listed = fresh_.listed[cell];
  if (listed & Fresh::kLines) {
    for (const std::int32_t j : fresh_.lines[cell]) {
      if (v.line_matches >= 2) break;
      ++counters_.new_object_tests;
      if (line_matches(lines[static_cast<std::size_t>(j)].geom, ex, ey, e.t, params_.line_add_distance_px) &&
          ++v.line_matches == 1) {
        v.line = j;
      }
    }
  }
  if (v.line_matches >= 1) return v;
  cluster_list_.clear();
  const auto& clusters = core.clusters();
  const int* snap = sv.clusters;
  std::size_t n_snap = static_cast<std::size_t>(sv.n_clusters);
  if (!sv.clusters_complete()) {  // more than the verdict holds inline
    grid_.matching_clusters(e, overflow_list_);
    snap = overflow_list_.data();
    n_snap = overflow_list_.size();
  }
  for (std::size_t k = 0; k < n_snap; ++k) {
    const int j = snap[k];
    if (clusters[static_cast<std::size_t>(j)].alive) cluster_list_.push_back(j);  // not merged or promoted meanwhile
  }
  if (listed & Fresh::kClusters) {
    for (const std::int32_t j : fresh_.clusters[cell]) {
      const Cluster& c = clusters[static_cast<std::size_t>(j)];
      if (!c.alive) continue;
      ++counters_.new_object_tests;
      if (cluster_matches(c.geom, ex, ey, params_.cluster_add_distance_px)) cluster_list_.push_back(j);
    }
  }
  v.clusters = cluster_list_.data();
  v.n_clusters = static_cast<int>(cluster_list_.size());
  return v;
}

void TbbBackend::commit_chunk(const EventBatch& ev, Chunk& c, bool by_worker, Window& w, TrackerCore& core) {
  std::size_t ready = by_worker ? c.ready.load(std::memory_order_acquire) : 0;
  for_each_passed(pass_->data() + c.begin, c.begin, c.end, core, passed_, [&](std::size_t i) {
    const Event e = ev[i];
    const std::size_t k = i - c.begin;
    if (by_worker && k >= ready) {
      // The helper is not this far yet: rather than match the events it is
      // about to match, match the last chunk nobody has claimed, while it
      // goes on (the helper would be idle once every chunk is matched, while
      // this thread still commits them).
      for (ready = c.ready.load(std::memory_order_acquire); k >= ready && match_from_back(w);) {
        ready = c.ready.load(std::memory_order_acquire);
      }
    }
    SnapVerdict sv;
    bool known = false;
    if (by_worker && k < ready) {
      known = VerdictCodes::unpack(c.codes[k], sv);
    } else if (by_worker) {
      c.overtaken.store(true, std::memory_order_relaxed);
    }
    if (!known) {
      grid_.match(e, sv);
      ++counters_.events_by_committer;
    }
    if ((sv.line_matches == 1 && core.lines().size() == grid_.lines()) || sv.line_matches >= 2) {
      // The common cases: one line of the copy and no line created since
      // (which could make it two), or two lines of the copy already (the
      // event is dropped, whatever was created since): complete() would
      // change nothing.
      MatchVerdict v;
      v.line_matches = sv.line_matches;
      v.line = sv.line;
      core.commit_filtered(e, v);
      return;
    }
    core.commit_filtered(e, complete(core, e, sv));
  });
}

std::size_t TbbBackend::chunk_size(std::size_t n) const {
  // chunks_per_thread chunks per thread, so that workers can match ahead of
  // the committer also in the short microbatches of a sparse scene.
  return std::clamp<std::size_t>(n / (std::max<std::size_t>(1, options_.chunks_per_thread) * static_cast<std::size_t>(threads_)),
                                 std::min(options_.min_chunk, options_.chunk), options_.chunk);
}

std::size_t TbbBackend::nchunks_for(std::size_t n) const {
  const std::size_t size = chunk_size(n);
  return (n + size - 1) / size;
}

void TbbBackend::process(const EventBatch& ev, std::size_t begin, std::size_t end, TrackerCore& core) {
  if (begin >= end) return;
  if (serial_) {
    serial_->process(ev, begin, end, core);
    return;
  }
  if (pass_ == nullptr || pass_->size() != ev.size()) throw std::logic_error("TbbBackend: process() before prepare()");
  if (lazy_) {  // each microbatch of the batch once, in order: the filter sees the stream in order
    for (std::size_t i = begin; i < end; ++i) own_pass_[i] = sae_->process(ev[i]) ? 1 : 0;
  }
  const std::size_t n = end - begin;
  if (guard_.solo()) {  // the reference's match and commit, on this thread
    if (n >= options_.helper_min_events && threads_ > 1 && nchunks_for(n) > 1) ++counters_.handoffs;  // as asked for
    solo_index_.commit(ev, begin, end, pass_->data() + begin, core, solo_matches_);
    return;
  }
  sync_grid(core, ev.t[begin]);
  if (!grid_.covers(ev.t[begin]) || !grid_.covers(ev.t[end - 1])) {
    throw std::logic_error("TbbBackend: a microbatch crosses a refit tick");
  }
  const std::size_t size = chunk_size(n);
  const std::size_t nchunks = (n + size - 1) / size;
  while (chunks_.size() < nchunks) chunks_.push_back(std::make_unique<Chunk>());
  for (std::size_t j = 0; j < nchunks; ++j) {
    Chunk& c = *chunks_[j];
    c.begin = begin + j * size;
    c.end = std::min(end, c.begin + size);
    c.codes.resize(c.end - c.begin);  // here, never by a worker: the committer reads it meanwhile
    c.claimed.store(false, std::memory_order_relaxed);
    c.overtaken.store(false, std::memory_order_relaxed);
    c.ready.store(0, std::memory_order_relaxed);
  }
  counters_.match_chunks += nchunks;

  // Workers match chunks ahead of the committer, which commits them in order.
  // A chunk no worker has claimed yet the committer claims and matches
  // itself, and it never waits for a worker either (Chunk), so one thread
  // alone does everything and a slow worker costs only its unfinished part.
  // While a worker's chunk is not ready, the committer matches the last
  // unclaimed chunk instead (commit_chunk): meeting the worker in the middle
  // left the worker idle while the committer committed the second half.
  Window window;
  window.events = &ev;
  window.chunks = nchunks;
  window.back = nchunks;
  const auto commit_all = [&] {
    for (std::size_t j = 0; j < nchunks; ++j) {
      Chunk& c = *chunks_[j];
      commit_chunk(ev, c, !c.claim(), window, core);
    }
  };
  const std::size_t helpers =
      n < options_.helper_min_events ? 0 : std::min<std::size_t>(static_cast<std::size_t>(threads_ - 1), nchunks - 1);
  if (helpers == 0) {  // one thread, or one chunk: nothing to hand over, no task to start
    commit_all();  // every claim succeeds: no chunk is a worker's, none is matched from the back
    return;
  }
  // Helpers are a task per helper (a worker waiting in the arena takes it)
  // and the worker filtering ahead, which looks for this window between
  // slices of its batch (help_open_window).
  ++counters_.handoffs;
  share(open_window_, window, helpers, [this](Window& w) { help(w); }, commit_all);
}

std::vector<BackendFigure> TbbBackend::figures() const {
  // Figures that do not depend on the schedule, except tbb_trickle_batches
  // (on a live input, the batches its timing gives) and tbb_solo_batches
  // (where it is not 0, the parallel path's work figures depend on it too).
  return {{"tbb_threads", static_cast<std::int64_t>(threads_)},
          {"tbb_path", std::string(serial_ ? "reference" : "parallel")},
          {"tbb_filter_tiles", static_cast<std::int64_t>(tiles_ ? tiles_->tiles() : 0)},
          {"tbb_grid_builds", counters_.grid_builds},
          {"tbb_match_chunks", counters_.match_chunks},
          {"tbb_new_object_tests", counters_.new_object_tests},
          {"tbb_handoffs", counters_.handoffs},
          {"tbb_trickle_batches", counters_.trickle_batches},
          {"tbb_solo_batches", counters_.solo_batches}};
}

}  // namespace pltrack
