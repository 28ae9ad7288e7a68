#include "tbb/tile_filter.hpp"

#include "tbb/handoff.hpp"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>

namespace pltrack {
namespace {

constexpr std::uint32_t kCore = 0x80000000u;
// Events per bucketing chunk: enough work per task, few count rows.
constexpr std::size_t kChunkEvents = 8192;
constexpr std::size_t kMaxChunks = 64;

}  // namespace

TileFilter::TileFilter(SensorSize sensor, const Params& params, int tile_px)
    : sensor_(sensor), fp_(FilterParams::from(params)), tile_px_(std::max(1, tile_px)) {
  tiles_x_ = (sensor.width + tile_px_ - 1) / tile_px_;
  tiles_y_ = (sensor.height + tile_px_ - 1) / tile_px_;
  const int r = fp_.radius;
  tiles_.reserve(static_cast<std::size_t>(tiles_x_) * tiles_y_);
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      // Clipped to the sensor, so that filter_verdict clips the
      // neighbourhood of an edge pixel exactly where SaeFilter does.
      const int x0 = std::max(0, tx * tile_px_ - r), x1 = std::min(sensor.width - 1, (tx + 1) * tile_px_ - 1 + r);
      const int y0 = std::max(0, ty * tile_px_ - r), y1 = std::min(sensor.height - 1, (ty + 1) * tile_px_ - 1 + r);
      tiles_.push_back({x0, y0, Surface(SensorSize{x1 - x0 + 1, y1 - y0 + 1})});
    }
  }
}

TileFilter::Span TileFilter::covering(int v, int extent, int tiles) const {
  const int r = fp_.radius;
  return {std::max(0, v - r) / tile_px_, std::min(tiles - 1, std::min(extent - 1, v + r) / tile_px_)};
}

void TileFilter::count_chunk(const EventBatch& ev, std::size_t begin, std::size_t end, std::uint32_t* counts) const {
  for (std::size_t i = begin; i < end; ++i) {
    const Span sx = covering(ev.x[i], sensor_.width, tiles_x_), sy = covering(ev.y[i], sensor_.height, tiles_y_);
    for (int ty = sy.lo; ty <= sy.hi; ++ty) {
      for (int tx = sx.lo; tx <= sx.hi; ++tx) ++counts[ty * tiles_x_ + tx];
    }
  }
}

void TileFilter::scatter_chunk(const EventBatch& ev, std::size_t begin, std::size_t end, std::uint32_t* offsets) {
  for (std::size_t i = begin; i < end; ++i) {
    const int x = ev.x[i], y = ev.y[i];
    const Span sx = covering(x, sensor_.width, tiles_x_), sy = covering(y, sensor_.height, tiles_y_);
    const int core = (y / tile_px_) * tiles_x_ + x / tile_px_;
    for (int ty = sy.lo; ty <= sy.hi; ++ty) {
      for (int tx = sx.lo; tx <= sx.hi; ++tx) {
        const int t = ty * tiles_x_ + tx;
        entries_[offsets[t]++] = static_cast<std::uint32_t>(i) | (t == core ? kCore : 0u);
      }
    }
  }
}

void TileFilter::run_tile(int t, const EventBatch& ev, std::vector<std::uint8_t>& pass) {
  Tile& tile = tiles_[static_cast<std::size_t>(t)];
  for (std::uint32_t k = tile_begin_[static_cast<std::size_t>(t)]; k < tile_begin_[static_cast<std::size_t>(t) + 1]; ++k) {
    const std::uint32_t entry = entries_[k];
    const std::size_t i = entry & ~kCore;
    Event e = ev[i];
    e.x = static_cast<std::uint16_t>(e.x - tile.x0);
    e.y = static_cast<std::uint16_t>(e.y - tile.y0);
    if (entry & kCore) pass[i] = filter_verdict(tile.sae, e, fp_) ? 1 : 0;
    tile.sae.set(e.p, e.x, e.y, e.t);
  }
}

void TileFilter::run(const EventBatch& ev, std::vector<std::uint8_t>& pass) {
  const std::size_t n = ev.size();
  if (n >= kCore) throw std::length_error("TileFilter: batch too large");
  pass.assign(n, 0);
  if (n == 0) return;
  const std::size_t ntiles = tiles_.size();
  const std::size_t chunks = std::clamp<std::size_t>(n / kChunkEvents, 1, kMaxChunks);
  auto chunk_begin = [&](std::size_t c) { return n * c / chunks; };

  // Bucketing in three steps (count, prefix sums, scatter) keeps each tile's
  // list in stream order: chunks are laid out in order inside every tile.
  // (Each body is built before publish(): the tasks read it. tbb/handoff.hpp)
  const auto count = [&](std::size_t c) {
    handoff::begin_task();
    count_chunk(ev, chunk_begin(c), chunk_begin(c + 1), counts_.data() + c * ntiles);
    handoff::end_task();
  };
  const auto scatter = [&](std::size_t c) {
    handoff::begin_task();
    scatter_chunk(ev, chunk_begin(c), chunk_begin(c + 1), counts_.data() + c * ntiles);
    handoff::end_task();
  };
  const auto tiles = [&](const oneapi::tbb::blocked_range<int>& r) {
    handoff::begin_task();
    for (int t = r.begin(); t < r.end(); ++t) run_tile(t, ev, pass);
    handoff::end_task();
  };
  counts_.assign(chunks * ntiles, 0);
  handoff::publish();
  oneapi::tbb::parallel_for(std::size_t{0}, chunks, count);
  handoff::joined();
  tile_begin_.assign(ntiles + 1, 0);
  std::uint32_t total = 0;
  for (std::size_t t = 0; t < ntiles; ++t) {
    tile_begin_[t] = total;
    for (std::size_t c = 0; c < chunks; ++c) {
      const std::uint32_t k = counts_[c * ntiles + t];
      counts_[c * ntiles + t] = total;  // becomes the chunk's write offset
      total += k;
    }
  }
  tile_begin_[ntiles] = total;
  entries_.resize(total);
  handoff::publish();
  oneapi::tbb::parallel_for(std::size_t{0}, chunks, scatter);
  handoff::joined();
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<int>(0, static_cast<int>(ntiles), 1), tiles);
  handoff::joined();
}

}  // namespace pltrack
