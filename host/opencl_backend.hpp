// The OpenCL backend: the filter for a whole input batch and the distance
// tests of each microbatch run as kernels; the host applies their verdicts to
// TrackerCore in stream order. Output is byte-identical to the reference
// backend (docs/opencl.md explains why). Made with a RuntimeStart that is
// not up yet, it tracks on the host with the reference's code (SaeFilter,
// MatchIndex) until the runtime is up, then hands over to the device at an
// input batch boundary, the filter's surfaces uploaded: the verdicts are the
// same either way, so the bytes do not depend on when that happens.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "host/device.hpp"
#include "host/filter_stage.hpp"
#include "host/match_stage.hpp"
#include "host/runtime.hpp"
#include "host/runtime_start.hpp"
#include "reference/match_index.hpp"
#include "tracker/backend.hpp"
#include "reference/reference_backend.hpp"

namespace pltrack::opencl {

struct OpenClOptions {
  // Microbatches with fewer filtered events than this are matched on the
  // host (the reference's MatchIndex and the rule functions of
  // tracker/match.hpp: the same verdicts by definition); the others by the
  // match kernel. A count, never a time: the choice is deterministic.
  // kAutoMatchMin: kCpuMatchMin on a CPU device, kGpuMatchMin on others
  // (docs/opencl.md, "Host or kernel matching").
  static constexpr std::size_t kAutoMatchMin = static_cast<std::size_t>(-1);
  static constexpr std::size_t kNeverKernel = static_cast<std::size_t>(-2);  // every microbatch on the host
  // On PoCL (2 CPU cores) the kernel path was slower than host matching at
  // every microbatch size measured, 1 to 65,535 filtered events (no
  // crossover: docs/opencl.md), so a CPU device matches every one on the host.
  static constexpr std::size_t kCpuMatchMin = kNeverKernel;
  static constexpr std::size_t kGpuMatchMin = 256;
  std::size_t match_min_events = kAutoMatchMin;
  // The filter of a read chunk runs as pieces of at most this many events
  // (the first one a quarter of it), each read back on its own
  // (non-blocking): the host commits the first pieces while the device
  // filters the later ones.
  std::size_t filter_piece = 8192;
  // Which filter kernels, and their tiles (empty: default_filter_layout of the device).
  std::optional<FilterLayout> filter_layout;
  std::optional<FilterKernels> filter_kernels;  // overrides the layout's kernels
  // Objects created inside a microbatch: when the events left in it can hit
  // (by a conservative box) at most this many times the new objects not yet
  // covered by a kernel result, the host tests those few; otherwise a delta
  // kernel launch tests the events that can hit any new object.
  std::size_t host_hits_max = 4;
  bool use_grid = true;  // main launches test only the objects of the event's grid cell
  // Start-up (the RuntimeStart constructor): the device takes over at the
  // first input batch, from batch `device_from_batch` on, at which the
  // runtime is up; the batches before run on the host. wait_for_device: at
  // batch device_from_batch, wait for the runtime (a hand-over point that
  // does not depend on timing: tests).
  std::size_t device_from_batch = 0;
  bool wait_for_device = false;
  // The whole-stream feed (Backend::feed) decodes up to this many input
  // batches ahead on a thread of its own (tracker/read_ahead.hpp) while the
  // calling thread tracks; 0: it reads each batch itself, as it does on a
  // live input (BatchSource::live). Speed only: the batches reach the
  // tracker in the same order either way.
  std::size_t read_ahead = 2;
};

struct OpenClCounters {
  std::uint64_t host_start_batches = 0;      // input batches tracked on the host while the runtime came up
  std::uint64_t host_start_events = 0;       // their events
  std::uint64_t filter_batches = 0;
  std::uint64_t filter_pieces = 0;           // filter launches (pieces of read chunks)
  std::uint64_t host_matched_microbatches = 0; // microbatches below match_min_events, matched on the host
  std::uint64_t host_matched_events = 0;     // their filtered events
  std::uint64_t kernel_matched_events = 0;   // filtered events of the microbatches matched by the kernel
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
  double startup_wait_s = 0;   // host time blocked waiting for the runtime (hand-over or end of stream)
  double filter_kernel_s = 0;  // device time of the filter kernels (profiling events)
  double match_kernel_s = 0;   // device time of the match kernels (main and delta)
  double delta_kernel_s = 0;   // of which delta launches (objects created inside a microbatch)
  double transfer_s = 0;       // device time of uploads and read-backs
  double host_commit_s = 0;    // host time applying verdicts (steady_clock), delta launches excluded
  double host_snapshot_s = 0;  // host time building float records and the grid
  double host_wait_s = 0;      // host time blocked on the device (filter results, match launches + read-back)
  double host_match_s = 0;     // host time in microbatches matched on the host (MatchIndex + commit)
};

// Wall time of microbatches by path and size (filtered events, powers of
// two: bucket b holds counts in [2^b, 2^(b+1))), for the crossover of the
// two paths (bench/bench_crossover). Reported only, never used to decide.
struct MicrobatchCosts {
  static constexpr int kBuckets = 24;
  double seconds[2][kBuckets] = {};        // [0]: host-matched, [1]: kernel-matched
  std::uint64_t microbatches[2][kBuckets] = {};
  std::uint64_t events[2][kBuckets] = {};  // filtered events
};

class OpenClBackend final : public Backend {
 public:
  // On the device from the first event.
  OpenClBackend(std::shared_ptr<const Runtime> runtime, SensorSize sensor, const Params& params,
                const OpenClOptions& options = {});
  // On the host until `start` is up (OpenClOptions::device_from_batch).
  OpenClBackend(std::shared_ptr<RuntimeStart> start, SensorSize sensor, const Params& params,
                const OpenClOptions& options = {});
  ~OpenClBackend() override;

  std::string name() const override { return "opencl"; }
  void prepare(const EventBatch& events) override;
  void process(const EventBatch& events, std::size_t begin, std::size_t end, TrackerCore& core) override;
  void finish() override;
  void feed(BatchSource& source, std::size_t read_size, const TrackBatch& track) override;
  std::vector<BackendFigure> figures() const override;

  const OpenClCounters& counters() const { return counters_; }
  const MicrobatchCosts& microbatch_costs() const { return costs_; }
  std::size_t match_min_events() const { return match_min_; }
  OpenClTiming timing() const;
  bool on_device() const { return dev_ != nullptr; }

 private:
  // What runs on the device: made when it takes over.
  struct DeviceStages {
    DeviceStages(const Runtime& rt, SensorSize sensor, const Params& params, const FilterLayout& layout);
    cl::CommandQueue queue;        // filter pieces, in order
    cl::CommandQueue match_queue;  // match launches: they need only the pieces of their microbatch
    FilterStage filter;
    MatchStage match;
  };
  struct IndexedBox {
    Box box;
    int index;
  };

  void take_over();
  void wait_filter(std::size_t end);
  void match_on_host(const EventBatch& ev, std::size_t begin, std::size_t end, TrackerCore& core);
  void match_with_kernel(const EventBatch& ev, std::size_t begin, std::size_t end, TrackerCore& core);
  void sync_snapshot(const TrackerCore& core);
  void rebuild_grid();
  void update_boxes(const TrackerCore& core, Micros t_now, Micros t_last);
  bool hit(const TrackerCore& core, const Event& e, bool pending_only) const;
  void resolve_new_objects(const TrackerCore& core, const EventBatch& ev, std::size_t i, std::size_t end);
  MatchVerdict verdict(const TrackerCore& core, const Event& e, std::size_t k_main, std::size_t i);

  std::shared_ptr<RuntimeStart> start_;
  std::shared_ptr<const Runtime> runtime_;  // once up
  SensorSize sensor_;
  Params params_;
  OpenClOptions options_;
  std::size_t match_min_ = OpenClOptions::kNeverKernel;  // options_.match_min_events resolved for the device
  std::unique_ptr<DeviceStages> dev_;
  // Until the device takes over: the reference backend, and the latest event it saw.
  std::optional<ReferenceBackend> host_;
  Micros host_latest_ = kNever;
  std::size_t batches_ = 0;  // input batches prepared
  DeviceBatch batch_;
  mutable Profiler prof_;  // harvested when the device is idle (prepare, timing)
  std::vector<cl::Event> piece_events_;  // the filter pieces the current microbatch's launches read
  std::size_t pieces_ready_ = 0;  // batch_.pieces[0, pieces_ready_) are read back
  MatchIndex index_;              // host-matched microbatches
  std::vector<int> index_matches_;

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
  MicrobatchCosts costs_;
  double host_commit_s_ = 0, host_snapshot_s_ = 0, host_wait_s_ = 0, host_match_s_ = 0, startup_wait_s_ = 0;
};

}  // namespace pltrack::opencl
