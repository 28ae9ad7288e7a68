// The OpenCL backend: the filter for a whole input batch and the distance
// tests of each microbatch run as kernels; the host applies their verdicts to
// TrackerCore in stream order. Output is byte-identical to the reference
// backend (docs/opencl.md explains why).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "host/device.hpp"
#include "host/filter_stage.hpp"
#include "host/match_stage.hpp"
#include "host/runtime.hpp"
#include "tracker/backend.hpp"

namespace pltrack::opencl {

struct OpenClOptions {
  // Objects created inside a microbatch: when the events left in it can hit
  // (by a conservative box) at most this many times the new objects not yet
  // covered by a kernel result, the host tests those few; otherwise a delta
  // kernel launch tests the events that can hit any new object.
  std::size_t host_hits_max = 4;
  bool use_grid = true;  // main launches test only the objects of the event's grid cell
};

struct OpenClCounters {
  std::uint64_t filter_batches = 0;
  std::uint64_t match_launches = 0;          // main launches, one per microbatch
  std::uint64_t delta_launches = 0;          // launches for objects created inside a microbatch
  std::uint64_t snapshot_epochs = 0;         // snapshots rebuilt (one per tick interval with events)
  std::uint64_t host_confirmations = 0;      // events with a borderline / overflowed kernel verdict decided on the host
  std::uint64_t host_confirmation_tests = 0; // (event, object) tests behind them
  std::uint64_t list_overflows = 0;          // events whose kernel lists overflowed (full host re-test of the range)
  std::uint64_t host_tests_new_objects = 0;  // events tested on the host against objects created inside the microbatch
  std::uint64_t host_new_object_tests = 0;   // (event, object) tests behind them
};

struct OpenClTiming {
  double filter_kernel_s = 0;  // device time of the filter kernels (profiling events)
  double match_kernel_s = 0;   // device time of the match kernels (main and delta)
  double delta_kernel_s = 0;   // of which delta launches (objects created inside a microbatch)
  double transfer_s = 0;       // device time of uploads and read-backs
  double host_commit_s = 0;    // host time applying verdicts (steady_clock), delta launches excluded
  double host_snapshot_s = 0;  // host time building float records and the grid
  double host_wait_s = 0;      // host time blocked on the device (filter results, match launches + read-back)
};

class OpenClBackend final : public Backend {
 public:
  OpenClBackend(std::shared_ptr<const Runtime> runtime, SensorSize sensor, const Params& params,
                const OpenClOptions& options = {});

  std::string name() const override { return "opencl"; }
  void prepare(const EventBatch& events) override;
  void process(const EventBatch& events, std::size_t begin, std::size_t end, TrackerCore& core) override;
  std::vector<BackendFigure> figures() const override;

  const OpenClCounters& counters() const { return counters_; }
  OpenClTiming timing() const;
  const Runtime& runtime() const { return *runtime_; }

 private:
  struct IndexedBox {
    Box box;
    int index;
  };

  void wait_filter();
  void sync_snapshot(const TrackerCore& core);
  void rebuild_grid();
  void update_boxes(const TrackerCore& core, Micros t_now, Micros t_last);
  bool hit(const TrackerCore& core, const Event& e, bool pending_only) const;
  void resolve_new_objects(const TrackerCore& core, const EventBatch& ev, std::size_t i, std::size_t end);
  MatchVerdict verdict(const TrackerCore& core, const Event& e, std::size_t k_main, std::size_t i);

  std::shared_ptr<const Runtime> runtime_;
  SensorSize sensor_;
  Params params_;
  OpenClOptions options_;
  cl::CommandQueue queue_;
  FilterStage filter_;
  MatchStage match_;
  DeviceBatch batch_;
  Profiler prof_;
  bool pass_ready_ = false;

  // The snapshot of the current tick interval: records and grid cells of
  // every object, appended as objects appear.
  bool have_snapshot_ = false;
  std::uint64_t epoch_ = 0;
  Micros anchor_ = 0;
  std::vector<PlObjGeom> line_recs_, cluster_recs_;
  std::vector<CellRange> line_cells_, cluster_cells_;
  std::size_t lines_on_device_ = 0, clusters_on_device_ = 0;
  ObjectGrid grid_;
  bool grid_dirty_ = true;

  // The microbatch in progress.
  int main_lines_ = 0, main_clusters_ = 0;  // objects covered by the main launch: [0, main)
  std::vector<PlMatchOut> main_out_;
  // The latest delta launch: objects [main, delta) for the listed events.
  int delta_lines_ = 0, delta_clusters_ = 0;
  std::vector<std::uint32_t> delta_list_;
  std::vector<PlMatchOut> delta_out_;
  std::size_t delta_cursor_ = 0;
  // Boxes of the objects created in this microbatch (those that can match);
  // from *_pending_ on, not covered by the delta result.
  std::vector<IndexedBox> line_boxes_, cluster_boxes_;
  std::size_t line_pending_ = 0, cluster_pending_ = 0;
  std::size_t boxed_lines_ = 0, boxed_clusters_ = 0;
  bool host_mode_ = false;  // the pending objects are few hits away: the host tests them
  std::vector<std::uint32_t> scratch_list_;
  std::vector<int> cluster_list_;

  OpenClCounters counters_;
  double host_commit_s_ = 0, host_snapshot_s_ = 0, host_wait_s_ = 0;
};

}  // namespace pltrack::opencl
