// Exact filter verdicts (spec §3) of whole input batches, in parallel: the
// sensor is cut into square tiles; each tile keeps its own surfaces over its
// pixels plus a halo of `radius` px and runs, in stream order, every event
// that falls into that region. An event's verdict reads only its own pixel
// and the pixels within `radius` of it, all inside its tile's region, and
// every write to those pixels reaches that tile in stream order, so the
// tile's verdict is SaeFilter's. Tiles are independent: any schedule gives
// the same verdicts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/events.hpp"
#include "tracker/params.hpp"
#include "tracker/sae_filter.hpp"
#include "tracker/surface.hpp"

namespace pltrack {

class TileFilter {
 public:
  TileFilter(SensorSize sensor, const Params& params, int tile_px = 32);

  // pass[i] = the filter verdict of events[i] (1 = passed), continuing the
  // stream of earlier calls. Runs its parallel loops in the caller's task arena.
  void run(const EventBatch& events, std::vector<std::uint8_t>& pass);

  int tiles() const { return static_cast<int>(tiles_.size()); }

 private:
  struct Tile {
    int x0, y0;   // the region's origin (tile minus halo, clipped to the sensor)
    Surface sae;  // the region's surfaces, in region coordinates
  };
  struct Span {
    int lo, hi;  // inclusive tile range along one axis
  };
  // The tiles whose region (tile plus halo) holds coordinate v.
  Span covering(int v, int extent, int tiles) const;
  void count_chunk(const EventBatch& ev, std::size_t begin, std::size_t end, std::uint32_t* counts) const;
  void scatter_chunk(const EventBatch& ev, std::size_t begin, std::size_t end, std::uint32_t* offsets);
  void run_tile(int tile, const EventBatch& ev, std::vector<std::uint8_t>& pass);

  SensorSize sensor_;
  FilterParams fp_;
  int tile_px_;
  int tiles_x_, tiles_y_;
  std::vector<Tile> tiles_;
  // Per batch: the events of each tile, as batch indices with kCore set for
  // the events the tile decides (the others only write its halo).
  std::vector<std::uint32_t> entries_;
  std::vector<std::uint32_t> tile_begin_;  // tiles + 1 offsets into entries_
  std::vector<std::uint32_t> counts_;      // chunks x tiles
};

}  // namespace pltrack
