// The oneTBB backend: the per-event work in parallel on every core, the
// sequential commit through the shared TrackerCore, as the opencl backend
// splits it (docs/tbb.md). Filter verdicts come from TileFilter (exact by
// construction); match verdicts of a microbatch come from worker threads
// against a frozen MatchGrid, while the calling thread commits the events in
// stream order and completes each verdict with the objects created after the
// grid was built. Results never depend on the schedule.
#pragma once

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "tbb/match_grid.hpp"
#include "tbb/tile_filter.hpp"
#include "tracker/backend.hpp"

namespace pltrack {

struct TbbOptions {
  int threads = 0;            // task arena size; 0: every hardware thread
  int tile_px = 32;           // filter tiles
  int cell_px = 16;           // match grid cells
  std::size_t chunk = 1024;   // events per match task
  // Objects created since the grid was built that the commit tests one by
  // one; beyond this the next microbatch rebuilds the grid.
  std::size_t max_new_objects = 32;
};

struct TbbCounters {
  std::uint64_t grid_builds = 0;
  std::uint64_t match_chunks = 0;
  std::uint64_t events_by_committer = 0;  // matched by the committer itself: schedule-dependent, not in the summary
  std::uint64_t new_object_tests = 0;
};

class TbbBackend final : public Backend {
 public:
  TbbBackend(SensorSize sensor, const Params& params, const TbbOptions& options = {});
  ~TbbBackend() override;

  std::string name() const override { return "tbb"; }
  void prepare(const EventBatch& events) override;
  void process(const EventBatch& events, std::size_t begin, std::size_t end, TrackerCore& core) override;
  std::vector<BackendFigure> figures() const override;

  int threads() const { return threads_; }
  oneapi::tbb::task_arena& arena() { return arena_; }
  const TbbCounters& counters() const { return counters_; }

  // For a driver that filters ahead (tbb/feed.hpp): filter_ahead() may run
  // concurrently with process() (the filter's state is its own); the next
  // prepare() then takes `pass` instead of filtering. Batches must reach
  // filter_ahead() in stream order, each exactly once.
  void filter_ahead(const EventBatch& events, std::vector<std::uint8_t>& pass);
  void use_verdicts(std::vector<std::uint8_t>* pass) { ahead_ = pass; }

 private:
  struct Chunk;
  void sync_grid(const TrackerCore& core, Micros t_first);
  void match_chunk(const EventBatch& ev, Chunk& c) const;
  // by_worker: a worker claimed the chunk (its published verdicts are used).
  void commit_chunk(const EventBatch& ev, Chunk& c, bool by_worker, TrackerCore& core);
  MatchVerdict complete(const TrackerCore& core, const Event& e, const SnapVerdict& sv);

  const Params params_;
  const TbbOptions options_;
  const int threads_;
  // More threads than the hardware has (tests of other schedules): the
  // worker pool must grow to fill the arena.
  std::optional<oneapi::tbb::global_control> pool_;
  oneapi::tbb::task_arena arena_;
  TileFilter filter_;
  MatchGrid grid_;
  bool have_grid_ = false;
  std::uint64_t grid_epoch_ = 0;
  std::vector<std::uint8_t> own_pass_;
  std::vector<std::uint8_t>* ahead_ = nullptr;
  const std::vector<std::uint8_t>* pass_ = nullptr;  // the current batch's verdicts
  std::vector<std::unique_ptr<Chunk>> chunks_;
  std::vector<int> cluster_list_, overflow_list_;
  TbbCounters counters_;
};

}  // namespace pltrack
