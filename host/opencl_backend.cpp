#include "host/opencl_backend.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "host/verdict.hpp"
#include "tracker/match.hpp"
#include "tracker/read_ahead.hpp"

namespace pltrack::opencl {
namespace {

using Clock = std::chrono::steady_clock;

// Polls of a filter piece's read before the host blocks on it (wait_filter).
constexpr int kSpinYields = 2000;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::size_t resolve_match_min(std::size_t requested, const cl::Device& device) {
  if (requested != OpenClOptions::kAutoMatchMin) return requested;
  const cl_device_type type = device.getInfo<CL_DEVICE_TYPE>();
  return (type & CL_DEVICE_TYPE_CPU) != 0 ? OpenClOptions::kCpuMatchMin : OpenClOptions::kGpuMatchMin;
}

int size_bucket(std::size_t n) {
  int b = 0;
  while (n > 1 && b + 1 < MicrobatchCosts::kBuckets) n >>= 1, ++b;
  return b;
}

}  // namespace

OpenClBackend::DeviceStages::DeviceStages(const Runtime& rt, SensorSize sensor, const Params& params,
                                          const FilterLayout& layout)
    : queue(rt.context(), rt.device(), CL_QUEUE_PROFILING_ENABLE),
      match_queue(rt.context(), rt.device(), CL_QUEUE_PROFILING_ENABLE),
      filter(rt, queue, sensor, FilterParams::from(params), layout),
      match(rt, match_queue) {}

OpenClBackend::OpenClBackend(std::shared_ptr<const Runtime> runtime, SensorSize sensor, const Params& params,
                             const OpenClOptions& options)
    : OpenClBackend(std::make_shared<RuntimeStart>(std::move(runtime)), sensor, params,
                    [&] {
                      OpenClOptions o = options;
                      o.device_from_batch = 0;
                      o.wait_for_device = true;
                      return o;
                    }()) {}

OpenClBackend::OpenClBackend(std::shared_ptr<RuntimeStart> start, SensorSize sensor, const Params& params,
                             const OpenClOptions& options)
    : start_(std::move(start)), sensor_(sensor), params_(params), options_(options), index_(sensor) {
  params_.validate();
  if (options_.device_from_batch == 0 && (options_.wait_for_device || start_->ready())) {
    take_over();  // up already (or to be waited for): the device from the first event
  } else {
    host_.emplace(sensor, params_);
  }
}

OpenClBackend::~OpenClBackend() = default;

// The device takes over at an input batch boundary: the filter's surfaces
// go up as the host's filter left them; matching needs nothing (the
// snapshot is built from the core at the next kernel-matched microbatch).
void OpenClBackend::take_over() {
  const auto wait = Clock::now();
  runtime_ = start_->get();  // throws what stopped the runtime
  startup_wait_s_ += seconds_since(wait);
  match_min_ = resolve_match_min(options_.match_min_events, runtime_->device());
  FilterLayout layout = options_.filter_layout ? *options_.filter_layout : default_filter_layout(runtime_->device());
  if (options_.filter_kernels) layout.kernels = *options_.filter_kernels;
  try {
    dev_ = std::make_unique<DeviceStages>(*runtime_, sensor_, params_, layout);
    if (host_ && host_latest_ != kNever) dev_->filter.load_surfaces(host_->filter().surface(), host_latest_);
  } catch (const cl::Error& e) {
    throw std::runtime_error(describe(e, "OpenCL start-up"));
  }
  host_.reset();
}

void OpenClBackend::finish() {
  if (runtime_) return;
  const auto wait = Clock::now();
  runtime_ = start_->get();  // the stream ended on the host: the runtime's error, if any, is still the run's
  startup_wait_s_ += seconds_since(wait);
}

void OpenClBackend::feed(BatchSource& source, std::size_t read_size, const TrackBatch& track) {
  // A live input is read here: ahead, each write of the sender became a
  // batch of its own, and each batch a filter launch (at 1 M events/s live
  // the CPU load doubled and the p99 delay went from 0.3 to 4 ms).
  if (options_.read_ahead == 0 || source.live()) {
    Backend::feed(source, read_size, track);
    return;
  }
  ReadAhead ahead(source, read_size, options_.read_ahead);
  while (const EventBatch* batch = ahead.next()) track(*batch);
}

void OpenClBackend::prepare(const EventBatch& events) {
  if (!dev_ && batches_ >= options_.device_from_batch && (options_.wait_for_device || start_->ready())) take_over();
  ++batches_;
  if (!dev_) {
    ++counters_.host_start_batches;
    return;
  }
  // Every command of the previous batch completed (its verdicts were all
  // read back and its launches waited for): book their device times.
  prof_.harvest();
  try {
    // The first piece a quarter: the host waits for it before it can start,
    // and commits it while the device filters the second.
    const std::size_t piece = std::max<std::size_t>(1, options_.filter_piece);
    dev_->filter.enqueue(events, batch_, prof_, piece, std::max<std::size_t>(1, piece / 4));
  } catch (const cl::Error& e) {
    throw std::runtime_error(describe(e, "OpenCL filter"));
  }
  pieces_ready_ = 0;
  ++counters_.filter_batches;
  counters_.filter_pieces += batch_.pieces.size();
}

// Waits until the verdicts of events [0, end) are in pass_host: only the
// pieces up to the one holding end - 1, so later pieces keep filtering
// while the host commits.
void OpenClBackend::wait_filter(std::size_t end) {
  if (pieces_ready_ < batch_.pieces.size() && batch_.pieces[pieces_ready_].begin < end) {
    const auto start = Clock::now();
    while (pieces_ready_ < batch_.pieces.size() && batch_.pieces[pieces_ready_].begin < end) {
      const cl::Event& read = batch_.pieces[pieces_ready_].read;
      // Poll first, yielding the core (a CPU device's thread may be queued
      // on it), then block: a blocked host thread that the device wakes
      // waits for a time slice of its own on a loaded machine.
      for (int k = 0; k < kSpinYields && read.getInfo<CL_EVENT_COMMAND_EXECUTION_STATUS>() > CL_COMPLETE; ++k) {
        std::this_thread::yield();
      }
      read.wait();
      ++pieces_ready_;
    }
    host_wait_s_ += seconds_since(start);
  }
}

void OpenClBackend::sync_snapshot(const TrackerCore& core) {
  const auto start = Clock::now();
  if (!have_snapshot_ || core.snapshot_epoch() != epoch_) {
    // A tick ran: every geometry may have changed, indices were compacted.
    have_snapshot_ = true;
    epoch_ = core.snapshot_epoch();
    anchor_ = core.next_tick() - params_.refit_interval_us;
    line_recs_.clear();
    cluster_recs_.clear();
    line_cells_.clear();
    cluster_cells_.clear();
    lines_on_device_ = clusters_on_device_ = 0;
    grid_dirty_ = true;
    ++counters_.snapshot_epochs;
  }
  // Every event of this tick interval has t in [anchor, anchor + span].
  const Micros span = params_.refit_interval_us;
  const RecordWindow w{anchor_, span, sensor_};
  const auto& lines = core.lines();
  const auto& clusters = core.clusters();
  for (std::size_t j = line_recs_.size(); j < lines.size(); ++j) {
    line_recs_.push_back(line_record(lines[j].geom, w, params_.line_add_distance_px));
    line_cells_.push_back(box_cells(line_box(lines[j].geom, anchor_, anchor_ + span), sensor_));
    grid_dirty_ = true;
  }
  for (std::size_t j = cluster_recs_.size(); j < clusters.size(); ++j) {
    const Cluster& c = clusters[j];
    cluster_recs_.push_back(cluster_record(c.geom, c.alive, w, params_.cluster_add_distance_px));
    cluster_cells_.push_back(box_cells(cluster_box(c.geom, c.alive), sensor_));
    grid_dirty_ = true;
  }
  host_snapshot_s_ += seconds_since(start);
  dev_->match.upload(line_recs_, lines_on_device_, cluster_recs_, clusters_on_device_, prof_);
  lines_on_device_ = line_recs_.size();
  clusters_on_device_ = cluster_recs_.size();
}

void OpenClBackend::rebuild_grid() {
  const auto start = Clock::now();
  build_grid(line_cells_, cluster_cells_, sensor_, grid_);
  host_snapshot_s_ += seconds_since(start);
  dev_->match.upload_grid(grid_, prof_);
  grid_dirty_ = false;
}

void OpenClBackend::process(const EventBatch& ev, std::size_t begin, std::size_t end, TrackerCore& core) {
  if (begin >= end) return;
  if (!dev_) {  // before the device takes over: the reference backend itself
    host_->process(ev, begin, end, core);
    host_latest_ = ev.t[end - 1];
    counters_.host_start_events += end - begin;
    return;
  }
  wait_filter(end);
  const auto start = Clock::now();
  std::size_t passed = 0;
  for (std::size_t i = begin; i < end; ++i) passed += batch_.pass_host[i] != 0;
  if (passed == 0) {  // nothing to match: no launch
    for (std::size_t i = begin; i < end; ++i) core.commit_rejected(ev[i]);
    return;
  }
  const int path = passed < match_min_ ? 0 : 1;
  if (path == 0) {
    match_on_host(ev, begin, end, core);
    counters_.host_matched_events += passed;
    ++counters_.host_matched_microbatches;
  } else {
    match_with_kernel(ev, begin, end, core);
    counters_.kernel_matched_events += passed;
  }
  const int b = size_bucket(passed);
  const double s = seconds_since(start);
  costs_.seconds[path][b] += s;
  ++costs_.microbatches[path][b];
  costs_.events[path][b] += passed;
  if (path == 0) host_match_s_ += s;
}

// The reference's own match step: MatchIndex gives match_event's verdicts.
void OpenClBackend::match_on_host(const EventBatch& ev, std::size_t begin, std::size_t end, TrackerCore& core) {
  index_.commit(ev, begin, end, batch_.pass_host.data() + begin, core, index_matches_);
}

void OpenClBackend::match_with_kernel(const EventBatch& ev, std::size_t begin, std::size_t end, TrackerCore& core) {
  try {
    sync_snapshot(core);
    if (ev.t[begin] < anchor_ || ev.t[end - 1] - anchor_ > params_.refit_interval_us) {
      throw std::logic_error("OpenClBackend: a microbatch crosses a refit tick");
    }
    if (options_.use_grid && grid_dirty_) rebuild_grid();
    main_lines_ = static_cast<int>(lines_on_device_);
    main_clusters_ = static_cast<int>(clusters_on_device_);
    const MatchRange range{0, main_lines_, 0, main_clusters_, options_.use_grid};
    // The launch reads the verdicts of the pieces holding [begin, end).
    piece_events_.clear();
    for (const FilterPiece& p : batch_.pieces) {
      if (p.end > begin && p.begin < end) piece_events_.push_back(p.written);
    }
    const auto wait = Clock::now();
    dev_->match.run(batch_, begin, end - begin, nullptr, anchor_, range, main_out_, prof_, Stage::Match, &piece_events_);
    host_wait_s_ += seconds_since(wait);
    ++counters_.match_launches;
  } catch (const cl::Error& e) {
    throw std::runtime_error(describe(e, "OpenCL match"));
  }
  delta_lines_ = main_lines_;
  delta_clusters_ = main_clusters_;
  delta_list_.clear();
  delta_cursor_ = 0;
  line_boxes_.clear();
  cluster_boxes_.clear();
  line_pending_ = cluster_pending_ = 0;
  boxed_lines_ = static_cast<std::size_t>(main_lines_);
  boxed_clusters_ = static_cast<std::size_t>(main_clusters_);
  host_mode_ = false;
  const Micros t_last = ev.t[end - 1];

  const auto start = Clock::now();
  double excluded = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const Event e = ev[i];
    if (batch_.pass_host[i] == 0) {
      core.commit_rejected(e);
      continue;
    }
    if (core.lines().size() > boxed_lines_ || core.clusters().size() > boxed_clusters_) update_boxes(core, e.t, t_last);
    if (!host_mode_ && hit(core, e, true)) {
      const auto d = Clock::now();
      try {
        resolve_new_objects(core, ev, i, end);
      } catch (const cl::Error& err) {
        throw std::runtime_error(describe(err, "OpenCL match (delta)"));
      }
      excluded += seconds_since(d);
    }
    core.commit_filtered(e, verdict(core, e, i - begin, i));
  }
  host_commit_s_ += seconds_since(start) - excluded;
}

void OpenClBackend::update_boxes(const TrackerCore& core, Micros t_now, Micros t_last) {
  const auto& lines = core.lines();
  for (std::size_t j = boxed_lines_; j < lines.size(); ++j) {
    const Box b = line_box(lines[j].geom, t_now, t_last);
    if (b.x0 < b.x1) line_boxes_.push_back({b, static_cast<int>(j)});
  }
  boxed_lines_ = lines.size();
  const auto& clusters = core.clusters();
  for (std::size_t j = boxed_clusters_; j < clusters.size(); ++j) {
    const Box b = cluster_box(clusters[j].geom, clusters[j].alive);
    if (b.x0 < b.x1) cluster_boxes_.push_back({b, static_cast<int>(j)});
  }
  boxed_clusters_ = clusters.size();
  host_mode_ = false;  // new objects: decide again at their first hit
}

bool OpenClBackend::hit(const TrackerCore& core, const Event& e, bool pending_only) const {
  const double ex = e.x, ey = e.y;
  for (std::size_t q = pending_only ? line_pending_ : 0; q < line_boxes_.size(); ++q) {
    if (line_boxes_[q].box.contains(ex, ey)) return true;
  }
  const auto& clusters = core.clusters();
  for (std::size_t q = pending_only ? cluster_pending_ : 0; q < cluster_boxes_.size(); ++q) {
    const IndexedBox& b = cluster_boxes_[q];
    if (clusters[static_cast<std::size_t>(b.index)].alive && b.box.contains(ex, ey)) return true;
  }
  return false;
}

// Event i (and maybe later ones) can hit objects created in this microbatch
// that no kernel result covers: either the host tests the few events that can
// (host mode), or a delta launch tests every event that can hit any new object
// against all new objects.
void OpenClBackend::resolve_new_objects(const TrackerCore& core, const EventBatch& ev, std::size_t i, std::size_t end) {
  std::size_t pending_hits = 0;
  for (std::size_t j = i; j < end && pending_hits <= options_.host_hits_max; ++j) {
    if (batch_.pass_host[j] != 0 && hit(core, ev[j], true)) ++pending_hits;
  }
  if (pending_hits <= options_.host_hits_max) {
    host_mode_ = true;
    return;
  }
  sync_snapshot(core);  // uploads the new records
  scratch_list_.clear();
  for (std::size_t j = i; j < end; ++j) {
    if (batch_.pass_host[j] != 0 && hit(core, ev[j], false)) scratch_list_.push_back(static_cast<std::uint32_t>(j));
  }
  delta_list_.swap(scratch_list_);
  delta_lines_ = static_cast<int>(lines_on_device_);
  delta_clusters_ = static_cast<int>(clusters_on_device_);
  const MatchRange range{main_lines_, delta_lines_, main_clusters_, delta_clusters_, false};
  const auto wait = Clock::now();
  dev_->match.run(batch_, 0, 0, &delta_list_, anchor_, range, delta_out_, prof_, Stage::Delta, &piece_events_);
  host_wait_s_ += seconds_since(wait);
  delta_cursor_ = 0;
  line_pending_ = line_boxes_.size();
  cluster_pending_ = cluster_boxes_.size();
  ++counters_.delta_launches;
}

MatchVerdict OpenClBackend::verdict(const TrackerCore& core, const Event& e, std::size_t k, std::size_t i) {
  VerdictBuilder vb(core.lines(), core.clusters(), e, params_.line_add_distance_px, params_.cluster_add_distance_px,
                    cluster_list_);
  // The delta result of this event, if it was listed (events not listed
  // cannot hit any object the delta covers).
  while (delta_cursor_ < delta_list_.size() && delta_list_[delta_cursor_] < i) ++delta_cursor_;
  const PlMatchOut* delta =
      delta_cursor_ < delta_list_.size() && delta_list_[delta_cursor_] == i ? &delta_out_[delta_cursor_] : nullptr;
  const double ex = e.x, ey = e.y;
  vb.kernel_lines(main_out_[k], 0, main_lines_);
  if (delta) vb.kernel_lines(*delta, main_lines_, delta_lines_);
  for (std::size_t q = line_pending_; q < line_boxes_.size(); ++q) {
    if (line_boxes_[q].box.contains(ex, ey)) vb.host_line(line_boxes_[q].index);
  }
  if (!vb.lines_decided()) {
    vb.kernel_clusters(main_out_[k], 0, main_clusters_);
    if (delta) vb.kernel_clusters(*delta, main_clusters_, delta_clusters_);
    for (std::size_t q = cluster_pending_; q < cluster_boxes_.size(); ++q) {
      if (cluster_boxes_[q].box.contains(ex, ey)) vb.host_cluster(cluster_boxes_[q].index);
    }
  }
  if (vb.confirmed()) ++counters_.host_confirmations;
  if (vb.overflowed()) ++counters_.list_overflows;
  if (vb.tested_new()) ++counters_.host_tests_new_objects;
  counters_.host_confirmation_tests += vb.confirm_tests();
  counters_.host_new_object_tests += vb.new_tests();
  return vb.verdict();
}

OpenClTiming OpenClBackend::timing() const {
  prof_.harvest();  // the last batch's commands (all completed: their results were waited for)
  OpenClTiming t;
  t.startup_wait_s = startup_wait_s_;
  t.filter_kernel_s = prof_.seconds(Stage::Filter);
  t.match_kernel_s = prof_.seconds(Stage::Match) + prof_.seconds(Stage::Delta);
  t.delta_kernel_s = prof_.seconds(Stage::Delta);
  t.transfer_s = prof_.seconds(Stage::Transfer);
  t.host_commit_s = host_commit_s_;
  t.host_snapshot_s = host_snapshot_s_;
  t.host_wait_s = host_wait_s_;
  t.host_match_s = host_match_s_;
  return t;
}

std::vector<BackendFigure> OpenClBackend::figures() const {
  const OpenClCounters& c = counters_;
  const OpenClTiming t = timing();
  std::vector<BackendFigure> f;
  if (runtime_) {  // up (finish() waits for it)
    f = {
        {"opencl_device", runtime_->device_name()},
        {"opencl_device_index", static_cast<std::int64_t>(runtime_->device_index())},
        {"opencl_compute_units", static_cast<std::int64_t>(runtime_->compute_units())},
        {"kernel_sources", std::string(runtime_->sources_origin())},
        {"kernel_cache", std::string(runtime_->cache_status())},
        {"time_build_s", runtime_->build_seconds()},
    };
  }
  const std::vector<BackendFigure> rest = {
      {"host_start_batches", c.host_start_batches},
      {"host_start_events", c.host_start_events},
      {"time_startup_wait_s", t.startup_wait_s},
      {"host_confirmations", c.host_confirmations},
      {"host_confirmation_tests", c.host_confirmation_tests},
      {"kernel_list_overflows", c.list_overflows},
      {"host_tests_new_objects", c.host_tests_new_objects},
      {"host_new_object_tests", c.host_new_object_tests},
      {"filter_batches", c.filter_batches},
      {"filter_pieces", c.filter_pieces},
      {"match_min_events", match_min_ >= OpenClOptions::kNeverKernel
                               ? BackendFigure{"", std::string("never")}.value
                               : BackendFigure{"", static_cast<std::uint64_t>(match_min_)}.value},
      {"host_matched_microbatches", c.host_matched_microbatches},
      {"host_matched_events", c.host_matched_events},
      {"kernel_matched_events", c.kernel_matched_events},
      {"match_launches", c.match_launches},
      {"delta_launches", c.delta_launches},
      {"snapshot_epochs", c.snapshot_epochs},
      {"records_uploaded", static_cast<std::uint64_t>(dev_ ? dev_->match.records_uploaded() : 0)},
      {"time_filter_kernel_s", t.filter_kernel_s},
      {"time_match_kernel_s", t.match_kernel_s},
      {"time_delta_kernel_s", t.delta_kernel_s},
      {"time_transfer_s", t.transfer_s},
      {"time_host_commit_s", t.host_commit_s},
      {"time_host_snapshot_s", t.host_snapshot_s},
      {"time_host_wait_s", t.host_wait_s},
      {"time_host_match_s", t.host_match_s},
  };
  f.insert(f.end(), rest.begin(), rest.end());
  return f;
}

}  // namespace pltrack::opencl
