#include "tbb/tbb_backend.hpp"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "tbb/handoff.hpp"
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
struct TbbBackend::Chunk {
  std::size_t begin = 0, end = 0;
  std::vector<SnapVerdict> verdicts;  // by event, valid for passed events below `ready`
  std::atomic<bool> claimed{false};
  std::atomic<bool> overtaken{false};
  std::atomic<std::size_t> ready{0};  // verdicts [0, ready) are written
};

namespace {

// Events between two publications of a worker's progress.
constexpr std::size_t kPublishEvery = 64;

}  // namespace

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
      grid_(sensor, params, options.cell_px) {
  params_.validate();
  fresh_.lines.resize(grid_.cells());
  fresh_.clusters.resize(grid_.cells());
  if (options_.chunk == 0) throw std::invalid_argument("TbbBackend: chunk must be >= 1");
  if (threads_ >= options_.tile_filter_min_threads) {
    tiles_.emplace(sensor, params, options.tile_px);
  } else {
    sae_.emplace(sensor, params);
  }
}

TbbBackend::~TbbBackend() = default;

void TbbBackend::prepare(const EventBatch& events) {
  if (ahead_ != nullptr) {
    if (ahead_->size() != events.size()) throw std::logic_error("TbbBackend: verdicts filtered ahead for another batch");
    pass_ = ahead_;
    ahead_ = nullptr;
    return;
  }
  filter_ahead(events, own_pass_);
  pass_ = &own_pass_;
}

void TbbBackend::filter_ahead(const EventBatch& events, std::vector<std::uint8_t>& pass) {
  if (sae_) {  // one pass on this thread (in the pipeline: a stage of its own)
    const std::size_t n = events.size();
    pass.resize(n);
    for (std::size_t i = 0; i < n; ++i) pass[i] = sae_->process(events[i]) ? 1 : 0;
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

void TbbBackend::Loop::run(std::size_t n, const Body& body) {
  // Isolated: a thread waiting here takes only these iterations, never
  // another pipeline stage's work, which would hold up the ticks.
  const auto range = [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
    handoff::begin_task();
    body(oneapi::tbb::this_task_arena::current_thread_index(), r.begin(), r.end());
    handoff::end_task();
  };
  const auto all = [&] {
    handoff::begin_task();
    oneapi::tbb::this_task_arena::isolate(
        [&] { oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, n, 1), range); });
    handoff::joined();
    handoff::end_task();
  };
  handoff::publish();
  owner_.arena_.execute(all);
  handoff::joined();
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
  }
  fresh_.touched.clear();
  fresh_.lines_seen = grid_.lines();
  fresh_.clusters_seen = grid_.clusters();
  have_grid_ = true;
  grid_epoch_ = core.snapshot_epoch();
  ++counters_.grid_builds;
}

void TbbBackend::match_chunk(const EventBatch& ev, Chunk& c) const {
  const std::vector<std::uint8_t>& pass = *pass_;
  for (std::size_t i = c.begin; i < c.end; ++i) {
    if (pass[i]) grid_.match(ev[i], c.verdicts[i - c.begin]);
    const std::size_t done = i + 1 - c.begin;
    if (done % kPublishEvery == 0 || i + 1 == c.end) {
      c.ready.store(done, std::memory_order_release);
      if (c.overtaken.load(std::memory_order_relaxed)) return;
    }
  }
}

void TbbBackend::sync_fresh(const TrackerCore& core) {
  const auto list = [&](std::vector<std::vector<std::int32_t>>& by_cell, std::size_t j) {
    for (const std::uint32_t c : fresh_.cells) {
      by_cell[c].push_back(static_cast<std::int32_t>(j));
      fresh_.touched.push_back(c);
    }
    fresh_.cells.clear();
  };
  for (; fresh_.lines_seen < core.lines().size(); ++fresh_.lines_seen) {
    grid_.line_cells(core.lines()[fresh_.lines_seen].geom, fresh_.cells);
    list(fresh_.lines, fresh_.lines_seen);
  }
  for (; fresh_.clusters_seen < core.clusters().size(); ++fresh_.clusters_seen) {
    grid_.cluster_cells(core.clusters()[fresh_.clusters_seen].geom, fresh_.cells);
    list(fresh_.clusters, fresh_.clusters_seen);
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
  for (const std::int32_t j : fresh_.lines[cell]) {
    if (v.line_matches >= 2) break;
    ++counters_.new_object_tests;
    if (line_matches(lines[static_cast<std::size_t>(j)].geom, ex, ey, e.t, params_.line_add_distance_px) &&
        ++v.line_matches == 1) {
      v.line = j;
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
  for (const std::int32_t j : fresh_.clusters[cell]) {
    const Cluster& c = clusters[static_cast<std::size_t>(j)];
    if (!c.alive) continue;
    ++counters_.new_object_tests;
    if (cluster_matches(c.geom, ex, ey, params_.cluster_add_distance_px)) cluster_list_.push_back(j);
  }
  v.clusters = cluster_list_.data();
  v.n_clusters = static_cast<int>(cluster_list_.size());
  return v;
}

void TbbBackend::commit_chunk(const EventBatch& ev, Chunk& c, bool by_worker, TrackerCore& core) {
  std::size_t ready = by_worker ? c.ready.load(std::memory_order_acquire) : 0;
  for_each_passed(pass_->data() + c.begin, c.begin, c.end, core, passed_, [&](std::size_t i) {
    const Event e = ev[i];
    const std::size_t k = i - c.begin;
    if (by_worker && k >= ready) ready = c.ready.load(std::memory_order_acquire);
    SnapVerdict own;
    const SnapVerdict* sv = &own;
    if (by_worker && k < ready) {
      sv = &c.verdicts[k];
    } else {
      if (by_worker) c.overtaken.store(true, std::memory_order_relaxed);
      grid_.match(e, own);
      ++counters_.events_by_committer;
    }
    if (sv->line_matches == 1 && core.lines().size() == grid_.lines()) {
      // The common case: one line of the copy and no line created since
      // (which could make it two): complete() would change nothing.
      MatchVerdict v;
      v.line_matches = 1;
      v.line = sv->line;
      core.commit_filtered(e, v);
      return;
    }
    core.commit_filtered(e, complete(core, e, *sv));
  });
}

void TbbBackend::process(const EventBatch& ev, std::size_t begin, std::size_t end, TrackerCore& core) {
  if (begin >= end) return;
  if (pass_ == nullptr || pass_->size() != ev.size()) throw std::logic_error("TbbBackend: process() before prepare()");
  sync_grid(core, ev.t[begin]);
  if (!grid_.covers(ev.t[begin]) || !grid_.covers(ev.t[end - 1])) {
    throw std::logic_error("TbbBackend: a microbatch crosses a refit tick");
  }
  const std::size_t n = end - begin;
  // About 8 chunks per thread, so that workers can match ahead of the
  // committer also in the short microbatches of a sparse scene.
  const std::size_t size =
      threads_ == 1 ? options_.chunk
                    : std::clamp<std::size_t>(n / (8 * static_cast<std::size_t>(threads_)),
                                              std::min(options_.min_chunk, options_.chunk), options_.chunk);
  const std::size_t nchunks = (n + size - 1) / size;
  while (chunks_.size() < nchunks) chunks_.push_back(std::make_unique<Chunk>());
  for (std::size_t j = 0; j < nchunks; ++j) {
    Chunk& c = *chunks_[j];
    c.begin = begin + j * size;
    c.end = std::min(end, c.begin + size);
    c.verdicts.resize(c.end - c.begin);  // here, never by a worker: the committer reads it meanwhile
    c.claimed.store(false, std::memory_order_relaxed);
    c.overtaken.store(false, std::memory_order_relaxed);
    c.ready.store(0, std::memory_order_relaxed);
  }
  counters_.match_chunks += nchunks;

  // Workers match chunks ahead of the committer, which commits them in order.
  // A chunk no worker has claimed yet the committer claims and matches
  // itself, and it never waits for a worker either (Chunk), so one thread
  // alone does everything and a slow worker costs only its unfinished part.
  auto claim = [](Chunk& c) { return !c.claimed.exchange(true, std::memory_order_relaxed); };
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  // Helpers take chunks from the end backwards, the committer from the
  // front: a helper that starts late still matches chunks the committer
  // reaches last, and once the committer has claimed a helper's next chunk
  // it has claimed every chunk before that one too, so the helper stops.
  auto worker = [&] {
    handoff::begin_task();
    for (std::size_t k; !stop.load(std::memory_order_relaxed) && (k = next.fetch_add(1, std::memory_order_relaxed)) < nchunks;) {
      Chunk& c = *chunks_[nchunks - 1 - k];
      if (!claim(c)) break;
      match_chunk(ev, c);
    }
    handoff::end_task();
  };
  const std::size_t helpers =
      n < options_.helper_min_events ? 0 : std::min<std::size_t>(static_cast<std::size_t>(threads_ - 1), nchunks - 1);
  const auto commit_all = [&] {
    for (std::size_t j = 0; j < nchunks; ++j) {
      Chunk& c = *chunks_[j];
      commit_chunk(ev, c, !claim(c), core);
    }
  };
  if (helpers == 0) {  // one thread, or one chunk: nothing to hand over, no task to start
    commit_all();
    return;
  }
  const auto match_and_commit = [&] {
    handoff::begin_task();
    // Isolated: while it waits for the helpers, this thread takes no other
    // work (a pipeline stage) that would hold up the commit.
    oneapi::tbb::this_task_arena::isolate([&] {
      oneapi::tbb::task_group tasks;
      for (std::size_t h = 0; h < helpers; ++h) tasks.run(worker);
      try {
        commit_all();
      } catch (...) {
        stop.store(true);
        tasks.wait();
        throw;
      }
      stop.store(true, std::memory_order_relaxed);  // workers still looking for chunks: none is left
      tasks.wait();
    });
    handoff::joined();
    handoff::end_task();
  };
  handoff::publish();
  arena_.execute(match_and_commit);
  handoff::joined();
}

std::vector<BackendFigure> TbbBackend::figures() const {
  // Only figures that do not depend on the schedule.
  return {{"tbb_threads", static_cast<std::int64_t>(threads_)},
          {"tbb_filter_tiles", static_cast<std::int64_t>(tiles_ ? tiles_->tiles() : 0)},
          {"tbb_grid_builds", counters_.grid_builds},
          {"tbb_match_chunks", counters_.match_chunks},
          {"tbb_new_object_tests", counters_.new_object_tests}};
}

}  // namespace pltrack
