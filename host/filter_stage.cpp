#include "host/filter_stage.hpp"

#include <algorithm>
#include <stdexcept>

#include "kernels/shared_types.h"

namespace pltrack::opencl {
namespace {

constexpr std::uint32_t kSerialMax = 1024;  // the top scan level is scanned by one work-item
constexpr Micros kAgeLimit = Micros{1} << 30;  // serial kernels: events within [base, base + 2^30) (filter.cl)
constexpr cl_uint kOld = 0x80000000u;          // PL_OLD

bool fits_serial(const FilterParams& p) {
  const auto ok = [](Micros v) { return v >= 0 && v < kAgeLimit; };
  return ok(p.refractory_same_us) && ok(p.refractory_opposite_us) && ok(p.max_age_us);
}

std::uint32_t chunks(std::uint32_t n) { return (n + PL_SCAN_CHUNK - 1) / PL_SCAN_CHUNK; }

}  // namespace

FilterLayout default_filter_layout(const cl::Device& device) {
  FilterLayout l;
  if ((device.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_CPU) != 0) {
    l.kernels = FilterKernels::Serial;
    l.tile_px = 64;  // if Tiles are asked for
  }
  return l;
}

FilterStage::FilterStage(const Runtime& rt, const cl::CommandQueue& queue, SensorSize sensor, const FilterParams& params,
                         const FilterLayout& layout)
    : context_(rt.context()), queue_(queue), sensor_(sensor), params_(params), layout_(layout) {
  const std::uint64_t plane = static_cast<std::uint64_t>(sensor.width) * static_cast<std::uint64_t>(sensor.height);
  if (sensor.width <= 0 || sensor.height <= 0 || 2 * plane >= (std::uint64_t{1} << 31)) {
    throw std::invalid_argument("OpenCL filter: unsupported sensor size " + std::to_string(sensor.width) + "x" +
                                std::to_string(sensor.height));
  }
  if (layout_.tile_px < 1 || layout_.tile_px > 4096 || (layout_.tile_px & (layout_.tile_px - 1)) != 0 ||
      layout_.block < 1 || params_.radius < 0 || params_.radius > 1000) {
    throw std::invalid_argument("OpenCL filter: bad tile layout (tile side a power of two) or window");
  }
  plane_ = static_cast<std::uint32_t>(plane);
  keys_ = 2 * plane_;
  if (layout_.kernels == FilterKernels::Serial && !fits_serial(params_)) layout_.kernels = FilterKernels::Tiles;
  const cl::Program& prog = rt.program();
  const cl::Device& dev = rt.device();
  // Only the kernels of the layout (each costs a little to create: a
  // backend is made per tracking run).
  fill_i64_ = KernelFn(prog, "pl_fill_i64", dev);
  if (layout_.kernels != FilterKernels::Serial) {
    scan_reduce_ = KernelFn(prog, "pl_scan_reduce", dev);
    scan_serial_ = KernelFn(prog, "pl_scan_serial", dev);
    scan_apply_ = KernelFn(prog, "pl_scan_apply", dev);
  }
  if (layout_.kernels == FilterKernels::Events) {
    fill_u32_ = KernelFn(prog, "pl_fill_u32", dev);
    histogram_ = KernelFn(prog, "pl_histogram", dev);
    scatter_ = KernelFn(prog, "pl_scatter", dev);
    sort_ = KernelFn(prog, "pl_sort_segments", dev);
    verdict_ = KernelFn(prog, "pl_filter_verdict", dev);
    update_ = KernelFn(prog, "pl_sae_update", dev);
  }

  Profiler setup;
  if (layout_.kernels != FilterKernels::Serial) {
    sae_ = cl::Buffer(context_, CL_MEM_READ_WRITE, std::size_t{keys_} * sizeof(cl_long));
    // Every cell starts at "never".
    fill_i64_.set_args(sae_, static_cast<cl_uint>(keys_), static_cast<cl_long>(kNever));
    launch(queue_, fill_i64_, keys_, Stage::Filter, setup);
  }
  if (layout_.kernels == FilterKernels::Events) {
    cnt_ = cl::Buffer(context_, CL_MEM_READ_WRITE, std::size_t{keys_} * sizeof(cl_uint));
    off_ = cl::Buffer(context_, CL_MEM_READ_WRITE, std::size_t{keys_} * sizeof(cl_uint));
  } else if (layout_.kernels == FilterKernels::Serial) {
    serial_ = KernelFn(prog, "pl_filter_serial", dev, 1);
    rebase_ = KernelFn(prog, "pl_sae32_rebase", dev);
    fill_u32_ = KernelFn(prog, "pl_fill_u32", dev);
    sae32_ = cl::Buffer(context_, CL_MEM_READ_WRITE, std::size_t{keys_} * sizeof(cl_int));
    fill_u32_.set_args(sae32_, static_cast<cl_uint>(keys_), kOld);  // every cell "old": never written
    launch(queue_, fill_u32_, keys_, Stage::Filter, setup);
  } else {
    const int ts = layout_.tile_px, r = params_.radius;
    tw_ = (sensor.width + ts - 1) / ts;
    th_ = (sensor.height + ts - 1) / ts;
    const std::uint64_t side = static_cast<std::uint64_t>(ts) + 2 * static_cast<std::uint64_t>(r);
    const std::uint64_t per_axis = static_cast<std::uint64_t>(2 * r / ts + 2);
    const std::uint64_t cells = static_cast<std::uint64_t>(tw_) * static_cast<std::uint64_t>(th_) * 2 * side * side;
    if (cells >= (std::uint64_t{1} << 31)) throw std::invalid_argument("OpenCL filter: tile regions too large");
    tiles_ = static_cast<std::uint32_t>(tw_ * th_);
    area_ = static_cast<std::uint32_t>(side * side);
    per_event_ = static_cast<std::uint32_t>(per_axis * per_axis);
    // Work-groups of up to tile_local work-items, as large as leaves at
    // least 32 of them: PoCL runs a work-group on one thread, and each costs
    // a few microseconds (1280 x 720 in 64 px tiles: 60 groups of 4).
    std::size_t cap = 1;
    while (cap * 2 <= layout_.tile_local && cap * 2 * 32 <= tiles_) cap *= 2;
    tile_count_ = KernelFn(prog, "pl_tile_count", dev, cap);
    tile_scatter_ = KernelFn(prog, "pl_tile_scatter", dev, cap);
    tile_filter_ = KernelFn(prog, "pl_tile_filter", dev, cap);
    tile_capture_ = KernelFn(prog, "pl_tile_capture", dev, cap);
    while ((1 << ts_log2_) < ts) ++ts_log2_;
    // Every tile's halo copy starts as the surfaces do: "never".
    scratch_ = cl::Buffer(context_, CL_MEM_READ_WRITE, static_cast<std::size_t>(cells) * sizeof(cl_long));
    fill_i64_.set_args(scratch_, static_cast<cl_uint>(cells), static_cast<cl_long>(kNever));
    launch(queue_, fill_i64_, static_cast<std::size_t>(cells), Stage::Filter, setup);
  }
  queue_.finish();
}

void FilterStage::scan(const cl::Buffer& in, const cl::Buffer& out, std::uint32_t n, std::vector<DeviceBuffer>& levels,
                       Profiler& prof) {
  std::vector<std::uint32_t> sizes;
  std::uint32_t m = n;
  do {
    m = chunks(m);
    sizes.push_back(m);
  } while (m > kSerialMax);
  if (levels.size() < sizes.size()) levels.resize(sizes.size());
  for (std::size_t l = 0; l < sizes.size(); ++l) levels[l].ensure(context_, std::size_t{sizes[l]} * sizeof(cl_uint));
  // Up: per-chunk sums, level after level.
  cl::Buffer src = in;
  std::uint32_t count = n;
  for (std::size_t l = 0; l < sizes.size(); ++l) {
    scan_reduce_.set_args(src, static_cast<cl_uint>(count), levels[l].get(), static_cast<cl_uint>(sizes[l]));
    launch(queue_, scan_reduce_, sizes[l], Stage::Filter, prof);
    src = levels[l].get();
    count = sizes[l];
  }
  scan_serial_.set_args(levels[sizes.size() - 1].get(), static_cast<cl_uint>(sizes.back()));
  launch(queue_, scan_serial_, 1, Stage::Filter, prof);
  // Down: each level's exclusive scan, offset by its chunk's base.
  for (std::size_t l = sizes.size(); l-- > 0;) {
    const bool bottom = l == 0;
    const cl::Buffer& from = bottom ? in : levels[l - 1].get();
    const cl::Buffer& to = bottom ? out : levels[l - 1].get();
    scan_apply_.set_args(from, to, static_cast<cl_uint>(bottom ? n : sizes[l - 1]), levels[l].get(),
                         static_cast<cl_uint>(sizes[l]));
    launch(queue_, scan_apply_, sizes[l], Stage::Filter, prof);
  }
}

void FilterStage::enqueue(const EventBatch& events, DeviceBatch& b, Profiler& prof, std::size_t piece,
                          std::size_t first_piece) {
  const std::size_t n = events.size();
  if (n >= (std::size_t{1} << 31)) throw std::invalid_argument("OpenCL filter: batch too large");
  // The kernels mark surface cells with 2^62 (filter.cl): times must stay
  // below 2^60 us in magnitude (36,000 years). Times are non-decreasing.
  constexpr Micros kLimit = Micros{1} << 60;
  if (n > 0 && (events.t.front() <= -kLimit || events.t.back() >= kLimit)) {
    throw std::invalid_argument("OpenCL filter: event times beyond +-2^60 us");
  }
  if (piece == 0) piece = 1;
  if (first_piece == 0 || first_piece > piece) first_piece = piece;
  const std::size_t largest = std::min(n, piece);
  b.n = n;
  b.t.ensure(context_, n * sizeof(cl_long));
  b.x.ensure(context_, n * sizeof(cl_ushort));
  b.y.ensure(context_, n * sizeof(cl_ushort));
  b.p.ensure(context_, n * sizeof(cl_uchar));
  b.pass.ensure(context_, n * sizeof(cl_uchar));
  if (layout_.kernels == FilterKernels::Events) {
    pos_.ensure(context_, largest * sizeof(cl_uint));
    slot_.ensure(context_, largest * sizeof(cl_uint));
  }
  b.pass_host.resize(n);
  b.pieces.clear();
  b.pass_ready = cl::Event();
  if (n == 0) return;
  static_assert(sizeof(Micros) == sizeof(cl_long));
  // Nothing starts before every command of the batch is enqueued: the first
  // write waits for a user event set at the end. PoCL starts a command as
  // soon as it is enqueued, and its worker threads then contend with the
  // host thread for the queue's lock (on a loaded 2-core machine each
  // contended enqueue cost tens of microseconds to milliseconds off the CPU).
  cl::UserEvent gate(context_);
  const std::vector<cl::Event> after{gate};
  // The events go up in three parts, each just before the first piece that
  // reads it: the first piece's, the second's, then the rest. The host waits
  // for the first piece, then commits it while the device filters the
  // second, which so does not wait behind the copy of the whole chunk.
  std::size_t uploaded = 0;
  int part = 0;
  for (std::size_t begin = 0; begin < n;) {
    const std::size_t end = piece_end(events, begin, begin == 0 ? first_piece : piece);
    if (end > uploaded) {
      const std::size_t to = part < 2 ? end : n;
      const std::size_t count = to - uploaded;
      write_async(queue_, b.t.get(), events.t, uploaded, count, prof, part == 0 ? &after : nullptr);
      write_async(queue_, b.x.get(), events.x, uploaded, count, prof);
      write_async(queue_, b.y.get(), events.y, uploaded, count, prof);
      write_async(queue_, b.p.get(), events.p, uploaded, count, prof);
      uploaded = to;
      ++part;
    }
    filter_piece_any(events, b, begin, end, prof);
    begin = end;
  }
  gate.setStatus(CL_COMPLETE);
  queue_.flush();
  b.pass_ready = b.pieces.back().read;
}

// The end of the piece from `begin`: at most `size` events and, for the
// serial kernels, less than 2^29 us from its first event (so that one move of
// the base keeps the whole piece within [base, base + 2^30)).
std::size_t FilterStage::piece_end(const EventBatch& events, std::size_t begin, std::size_t size) const {
  const std::size_t end = std::min(events.size(), begin + size);
  if (layout_.kernels != FilterKernels::Serial) return end;
  const auto first_far = std::lower_bound(events.t.begin() + static_cast<std::ptrdiff_t>(begin),
                                          events.t.begin() + static_cast<std::ptrdiff_t>(end),
                                          events.t[begin] + kAgeLimit / 2);
  return std::max(begin + 1, static_cast<std::size_t>(first_far - events.t.begin()));
}

void FilterStage::filter_piece_any(const EventBatch& events, DeviceBatch& b, std::size_t begin, std::size_t end,
                                   Profiler& prof) {
  if (layout_.kernels == FilterKernels::Events) filter_piece(b, begin, end, prof);
  else if (layout_.kernels == FilterKernels::Serial) filter_piece_serial(events, b, begin, end, prof);
  else filter_piece_tiles(b, begin, end, prof);
}

// Pieces run in order on the in-order queue: each sees the surfaces the
// earlier ones left, so the verdicts do not depend on the piece size.
void FilterStage::filter_piece(DeviceBatch& b, std::size_t begin, std::size_t end, Profiler& prof) {
  const std::size_t n = end - begin;
  const cl_uint nn = static_cast<cl_uint>(n), base = static_cast<cl_uint>(begin);
  const cl_uint width = static_cast<cl_uint>(sensor_.width), height = static_cast<cl_uint>(sensor_.height);
  const cl_uint plane = plane_;

  fill_u32_.set_args(cnt_, static_cast<cl_uint>(keys_), cl_uint{0});
  launch(queue_, fill_u32_, keys_, Stage::Filter, prof);
  histogram_.set_args(b.x.get(), b.y.get(), b.p.get(), nn, base, width, plane, cnt_, pos_.get(), sae_);
  launch(queue_, histogram_, n, Stage::Filter, prof);
  scan(cnt_, off_, keys_, levels_, prof);
  scatter_.set_args(b.x.get(), b.y.get(), b.p.get(), nn, base, width, plane, off_, pos_.get(), slot_.get());
  launch(queue_, scatter_, n, Stage::Filter, prof);
  sort_.set_args(b.x.get(), b.y.get(), b.p.get(), nn, base, width, plane, off_, cnt_, pos_.get(), slot_.get());
  launch(queue_, sort_, n, Stage::Filter, prof);
  FilterPiece fp;
  fp.begin = begin;
  fp.end = end;
  verdict_.set_args(b.t.get(), b.x.get(), b.y.get(), b.p.get(), nn, base, width, height, plane, sae_, off_, cnt_,
                    slot_.get(), static_cast<cl_long>(params_.refractory_same_us),
                    static_cast<cl_long>(params_.refractory_opposite_us), static_cast<cl_long>(params_.max_age_us),
                    static_cast<cl_int>(params_.radius), static_cast<cl_int>(params_.min_count), b.pass.get());
  fp.written = launch(queue_, verdict_, n, Stage::Filter, prof);
  update_.set_args(b.t.get(), b.x.get(), b.y.get(), b.p.get(), nn, base, width, plane, off_, cnt_, slot_.get(), sae_);
  launch(queue_, update_, n, Stage::Filter, prof);
  read_piece(b, std::move(fp), prof);
}

// The piece's verdicts into pass_host, non-blocking (after its kernels: in-order queue).
void FilterStage::read_piece(DeviceBatch& b, FilterPiece fp, Profiler& prof) {
  queue_.enqueueReadBuffer(b.pass.get(), CL_FALSE, fp.begin, fp.end - fp.begin, b.pass_host.data() + fp.begin, nullptr,
                           &fp.read);
  prof.add(Stage::Transfer, fp.read);
  b.pieces.push_back(std::move(fp));
}

// Events per block for a piece of n events: the layout's, or more where the
// counts (blocks x tiles) would pass 2^24 entries. Only the work split
// changes, never a verdict.
std::uint32_t FilterStage::block_for(std::size_t n) const {
  const std::uint64_t limit = std::uint64_t{1} << 24;
  const std::uint64_t need = (static_cast<std::uint64_t>(n) * tiles_ + limit - 1) / limit;
  return static_cast<std::uint32_t>(std::max<std::uint64_t>(layout_.block, need));
}

void FilterStage::filter_piece_tiles(DeviceBatch& b, std::size_t begin, std::size_t end, Profiler& prof) {
  const std::size_t n = end - begin;
  const cl_uint nn = static_cast<cl_uint>(n), base = static_cast<cl_uint>(begin);
  const cl_uint width = static_cast<cl_uint>(sensor_.width), height = static_cast<cl_uint>(sensor_.height);
  const cl_uint blk = block_for(n);
  const cl_uint nblocks = static_cast<cl_uint>((n + blk - 1) / blk);
  // (A buffer that grows is a new one; commands of earlier pieces keep the old one alive.)
  counts_.ensure(context_, std::size_t{nblocks} * tiles_ * sizeof(cl_uint));
  list_.ensure(context_, n * per_event_ * 16);  // PlTileEvent (filter.cl)
  const cl_int sh = ts_log2_, r = params_.radius, tw = tw_, th = th_;
  tile_count_.set_args(b.x.get(), b.y.get(), nn, base, sh, r, tw, th, blk, nblocks, counts_.get());
  launch(queue_, tile_count_, nblocks, Stage::Filter, prof);
  scan(counts_.get(), counts_.get(), nblocks * tiles_, levels_, prof);
  tile_scatter_.set_args(b.t.get(), b.x.get(), b.y.get(), b.p.get(), nn, base, sh, r, tw, th, blk, nblocks,
                         counts_.get(), list_.get());
  launch(queue_, tile_scatter_, nblocks, Stage::Filter, prof);
  FilterPiece fp;
  fp.begin = begin;
  fp.end = end;
  tile_filter_.set_args(base, width, height, plane_, sae_, sh, r, tw, th, nblocks, counts_.get(), list_.get(), scratch_,
                        static_cast<cl_long>(params_.refractory_same_us),
                        static_cast<cl_long>(params_.refractory_opposite_us), static_cast<cl_long>(params_.max_age_us),
                        static_cast<cl_int>(params_.min_count), b.pass.get());
  fp.written = launch(queue_, tile_filter_, tiles_, Stage::Filter, prof);
  tile_capture_.set_args(width, height, plane_, sae_, sh, r, tw, th, scratch_);
  launch(queue_, tile_capture_, tiles_, Stage::Filter, prof);
  read_piece(b, std::move(fp), prof);
}

// One work-item walks the piece in stream order (kernels/filter.cl,
// pl_filter_serial), on surfaces relative to base32_: the base moves to the
// piece's first event when its last one would be 2^30 us or more past it.
void FilterStage::filter_piece_serial(const EventBatch& events, DeviceBatch& b, std::size_t begin, std::size_t end,
                                      Profiler& prof) {
  const Micros t0 = events.t[begin], t1 = events.t[end - 1];
  if (!based_) {
    base32_ = t0;
    based_ = true;
  } else if (t1 - base32_ >= kAgeLimit) {  // then t0 > base32_: the piece spans less than 2^29 us
    rebase_.set_args(sae32_, static_cast<cl_uint>(keys_), static_cast<cl_long>(t0 - base32_));
    launch(queue_, rebase_, keys_, Stage::Filter, prof);
    base32_ = t0;
  }
  FilterPiece fp;
  fp.begin = begin;
  fp.end = end;
  serial_.set_args(b.t.get(), b.x.get(), b.y.get(), b.p.get(), static_cast<cl_uint>(end - begin),
                   static_cast<cl_uint>(begin), static_cast<cl_uint>(sensor_.width),
                   static_cast<cl_uint>(sensor_.height), plane_, sae32_, static_cast<cl_long>(base32_),
                   static_cast<cl_int>(params_.refractory_same_us), static_cast<cl_int>(params_.refractory_opposite_us),
                   static_cast<cl_int>(params_.max_age_us), static_cast<cl_int>(params_.radius),
                   static_cast<cl_int>(params_.min_count), b.pass.get());
  fp.written = launch(queue_, serial_, 1, Stage::Filter, prof);
  read_piece(b, std::move(fp), prof);
}

std::vector<Micros> FilterStage::read_surfaces() {
  std::vector<Micros> out(keys_);
  if (layout_.kernels == FilterKernels::Serial) {
    std::vector<cl_int> rel(keys_);
    queue_.enqueueReadBuffer(sae32_, CL_TRUE, 0, rel.size() * sizeof(cl_int), rel.data());
    for (std::size_t k = 0; k < rel.size(); ++k) {
      out[k] = rel[k] == static_cast<cl_int>(kOld) ? kNever : base32_ + rel[k];
    }
    return out;
  }
  queue_.enqueueReadBuffer(sae_, CL_TRUE, 0, out.size() * sizeof(Micros), out.data());
  return out;
}

void FilterStage::load_surfaces(const Surface& sae, Micros latest) {
  const std::size_t plane = plane_;
  if (sae.size().width != sensor_.width || sae.size().height != sensor_.height) {
    throw std::invalid_argument("OpenCL filter: surfaces of another sensor size");
  }
  if (layout_.kernels == FilterKernels::Serial) {
    // Relative to a base at the latest event: every cell is at or before it,
    // every later event within [base, base + 2^30) until the next rebase.
    std::vector<cl_int> rel(keys_);
    for (int p = 0; p < 2; ++p) {
      const Micros* cells = sae.plane(p);
      for (std::size_t k = 0; k < plane; ++k) {
        const Micros v = cells[k];
        rel[p * plane + k] = v == kNever || v < latest - kAgeLimit ? static_cast<cl_int>(kOld)
                                                                   : static_cast<cl_int>(v - latest);
      }
    }
    queue_.enqueueWriteBuffer(sae32_, CL_TRUE, 0, rel.size() * sizeof(cl_int), rel.data());
    base32_ = latest;
    based_ = true;
    return;
  }
  std::vector<Micros> cells(keys_);
  std::copy(sae.plane(0), sae.plane(0) + plane, cells.begin());
  std::copy(sae.plane(1), sae.plane(1) + plane, cells.begin() + static_cast<std::ptrdiff_t>(plane));
  queue_.enqueueWriteBuffer(sae_, CL_TRUE, 0, cells.size() * sizeof(Micros), cells.data());
  if (layout_.kernels == FilterKernels::Tiles) {
    // Each tile's halo copy as pl_tile_capture leaves it after a piece.
    Profiler setup;
    const cl_uint width = static_cast<cl_uint>(sensor_.width), height = static_cast<cl_uint>(sensor_.height);
    const cl_int sh = ts_log2_, r = params_.radius, tw = tw_, th = th_;
    tile_capture_.set_args(width, height, plane_, sae_, sh, r, tw, th, scratch_);
    launch(queue_, tile_capture_, tiles_, Stage::Filter, setup);
  }
  queue_.finish();
}

}  // namespace pltrack::opencl
