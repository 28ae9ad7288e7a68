#include "host/filter_stage.hpp"

#include <stdexcept>

#include "kernels/shared_types.h"

namespace pltrack::opencl {
namespace {

constexpr std::uint32_t kSerialMax = 1024;  // the top scan level is scanned by one work-item

std::uint32_t chunks(std::uint32_t n) { return (n + PL_SCAN_CHUNK - 1) / PL_SCAN_CHUNK; }

}  // namespace

FilterStage::FilterStage(const Runtime& rt, const cl::CommandQueue& queue, SensorSize sensor, const FilterParams& params)
    : context_(rt.context()), queue_(queue), sensor_(sensor), params_(params) {
  const std::uint64_t plane = static_cast<std::uint64_t>(sensor.width) * static_cast<std::uint64_t>(sensor.height);
  if (sensor.width <= 0 || sensor.height <= 0 || 2 * plane >= (std::uint64_t{1} << 31)) {
    throw std::invalid_argument("OpenCL filter: unsupported sensor size " + std::to_string(sensor.width) + "x" +
                                std::to_string(sensor.height));
  }
  plane_ = static_cast<std::uint32_t>(plane);
  keys_ = 2 * plane_;
  const cl::Program& prog = rt.program();
  const cl::Device& dev = rt.device();
  fill_u32_ = KernelFn(prog, "pl_fill_u32", dev);
  fill_i64_ = KernelFn(prog, "pl_fill_i64", dev);
  histogram_ = KernelFn(prog, "pl_histogram", dev);
  scan_reduce_ = KernelFn(prog, "pl_scan_reduce", dev);
  scan_serial_ = KernelFn(prog, "pl_scan_serial", dev);
  scan_apply_ = KernelFn(prog, "pl_scan_apply", dev);
  scatter_ = KernelFn(prog, "pl_scatter", dev);
  sort_ = KernelFn(prog, "pl_sort_segments", dev);
  verdict_ = KernelFn(prog, "pl_filter_verdict", dev);
  update_ = KernelFn(prog, "pl_sae_update", dev);

  sae_ = cl::Buffer(context_, CL_MEM_READ_WRITE, std::size_t{keys_} * sizeof(cl_long));
  cnt_ = cl::Buffer(context_, CL_MEM_READ_WRITE, std::size_t{keys_} * sizeof(cl_uint));
  off_ = cl::Buffer(context_, CL_MEM_READ_WRITE, std::size_t{keys_} * sizeof(cl_uint));
  std::uint32_t n = keys_;
  do {
    n = chunks(n);
    level_sizes_.push_back(n);
    levels_.emplace_back(context_, CL_MEM_READ_WRITE, std::size_t{n} * sizeof(cl_uint));
  } while (n > kSerialMax);

  // Every cell starts at "never".
  Profiler setup;
  fill_i64_.set_args(sae_, static_cast<cl_uint>(keys_), static_cast<cl_long>(kNever));
  launch(queue_, fill_i64_, keys_, Stage::Filter, setup);
  queue_.finish();
}

void FilterStage::scan(Profiler& prof) {
  // Up: per-chunk sums, level after level.
  cl::Buffer in = cnt_;
  std::uint32_t n = keys_;
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    scan_reduce_.set_args(in, static_cast<cl_uint>(n), levels_[l], static_cast<cl_uint>(level_sizes_[l]));
    launch(queue_, scan_reduce_, level_sizes_[l], Stage::Filter, prof);
    in = levels_[l];
    n = level_sizes_[l];
  }
  scan_serial_.set_args(levels_.back(), static_cast<cl_uint>(level_sizes_.back()));
  launch(queue_, scan_serial_, 1, Stage::Filter, prof);
  // Down: each level's exclusive scan, offset by its chunk's base.
  for (std::size_t l = levels_.size(); l-- > 0;) {
    const bool bottom = l == 0;
    const cl::Buffer& src = bottom ? cnt_ : levels_[l - 1];
    const cl::Buffer& dst = bottom ? off_ : levels_[l - 1];
    scan_apply_.set_args(src, dst, static_cast<cl_uint>(bottom ? keys_ : level_sizes_[l - 1]), levels_[l],
                         static_cast<cl_uint>(level_sizes_[l]));
    launch(queue_, scan_apply_, level_sizes_[l], Stage::Filter, prof);
  }
}

void FilterStage::enqueue(const EventBatch& events, DeviceBatch& b, Profiler& prof) {
  const std::size_t n = events.size();
  if (n >= (std::size_t{1} << 31)) throw std::invalid_argument("OpenCL filter: batch too large");
  // The kernels mark surface cells with 2^62 (filter.cl): times must stay
  // below 2^60 us in magnitude (36,000 years). Times are non-decreasing.
  constexpr Micros kLimit = Micros{1} << 60;
  if (n > 0 && (events.t.front() <= -kLimit || events.t.back() >= kLimit)) {
    throw std::invalid_argument("OpenCL filter: event times beyond +-2^60 us");
  }
  b.n = n;
  b.t.ensure(context_, n * sizeof(cl_long));
  b.x.ensure(context_, n * sizeof(cl_ushort));
  b.y.ensure(context_, n * sizeof(cl_ushort));
  b.p.ensure(context_, n * sizeof(cl_uchar));
  b.pass.ensure(context_, n * sizeof(cl_uchar));
  pos_.ensure(context_, n * sizeof(cl_uint));
  slot_.ensure(context_, n * sizeof(cl_uint));
  b.pass_host.resize(n);
  if (n == 0) return;
  static_assert(sizeof(Micros) == sizeof(cl_long));
  write_async(queue_, b.t.get(), events.t, 0, n, prof);
  write_async(queue_, b.x.get(), events.x, 0, n, prof);
  write_async(queue_, b.y.get(), events.y, 0, n, prof);
  write_async(queue_, b.p.get(), events.p, 0, n, prof);

  const cl_uint nn = static_cast<cl_uint>(n);
  const cl_uint width = static_cast<cl_uint>(sensor_.width), height = static_cast<cl_uint>(sensor_.height);
  const cl_uint plane = plane_;

  fill_u32_.set_args(cnt_, static_cast<cl_uint>(keys_), cl_uint{0});
  launch(queue_, fill_u32_, keys_, Stage::Filter, prof);
  histogram_.set_args(b.x.get(), b.y.get(), b.p.get(), nn, width, plane, cnt_, pos_.get(), sae_);
  launch(queue_, histogram_, n, Stage::Filter, prof);
  scan(prof);
  scatter_.set_args(b.x.get(), b.y.get(), b.p.get(), nn, width, plane, off_, pos_.get(), slot_.get());
  launch(queue_, scatter_, n, Stage::Filter, prof);
  sort_.set_args(b.x.get(), b.y.get(), b.p.get(), nn, width, plane, off_, cnt_, pos_.get(), slot_.get());
  launch(queue_, sort_, n, Stage::Filter, prof);
  verdict_.set_args(b.t.get(), b.x.get(), b.y.get(), b.p.get(), nn, width, height, plane, sae_, off_, cnt_, slot_.get(),
                    static_cast<cl_long>(params_.refractory_same_us), static_cast<cl_long>(params_.refractory_opposite_us),
                    static_cast<cl_long>(params_.max_age_us), static_cast<cl_int>(params_.radius),
                    static_cast<cl_int>(params_.min_count), b.pass.get());
  launch(queue_, verdict_, n, Stage::Filter, prof);
  update_.set_args(b.t.get(), b.x.get(), b.y.get(), b.p.get(), nn, width, plane, off_, cnt_, slot_.get(), sae_);
  launch(queue_, update_, n, Stage::Filter, prof);

  queue_.enqueueReadBuffer(b.pass.get(), CL_FALSE, 0, n, b.pass_host.data(), nullptr, &b.pass_ready);
  prof.add(Stage::Transfer, b.pass_ready);
}

std::vector<Micros> FilterStage::read_surfaces() {
  std::vector<Micros> out(keys_);
  queue_.enqueueReadBuffer(sae_, CL_TRUE, 0, out.size() * sizeof(Micros), out.data());
  return out;
}

}  // namespace pltrack::opencl
