// A spatial index for the match step: a uniform grid over the sensor that
// lists, per cell, the lines and clusters an event in that cell could match
// during the current tick interval, with compact copies of their geometry.
// Geometry is frozen between ticks and objects are only appended there
// (never moved or removed), so the grid is rebuilt once per tick and objects
// created since are added to it as they appear. The exact rule functions
// decide every candidate, in ascending index order, so the verdict is the
// one match_event gives; the grid only skips objects that cannot match, and
// the per-event cost follows the objects near the event, not all of them.
#pragma once

#include <cstdint>
#include <vector>

#include "core/events.hpp"
#include "tracker/tracker_core.hpp"

namespace pltrack {

class MatchIndex {
 public:
  explicit MatchIndex(SensorSize sensor);

  // Equal to match_event(core, e, matches) for every event and state.
  MatchVerdict match(const TrackerCore& core, const Event& e, std::vector<int>& matches);

  // The commit of events[begin, end) in stream order, with their filter
  // verdicts in pass[0, end - begin): rejected events as such, the others
  // with match()'s verdict. The reference backend's commit loop, and the
  // opencl backend's for the microbatches it matches on the host.
  void commit(const EventBatch& events, std::size_t begin, std::size_t end, const std::uint8_t* pass, TrackerCore& core,
              std::vector<int>& matches);

  // Queries answered from the grid (not by the full scan): for tests and benchmarks.
  std::uint64_t indexed_queries() const { return indexed_queries_; }

  static constexpr int kCellPx = 16;

  struct Box {
    int cx0, cy0, cx1, cy1;  // inclusive cell range; cx0 > cx1: in no cell
  };

 private:
  // The objects of one kind: a compressed-row grid of those present at the
  // last tick, and per-cell lists of those appended since (indices ascending
  // in both, and every appended index above every gridded one).
  struct Layer {
    std::vector<std::uint32_t> start;     // cells + 1 offsets into items
    std::vector<int> items;
    std::vector<std::vector<int>> added;  // per cell
    std::vector<std::uint32_t> touched;   // cells of `added` to clear at the next rebuild
    std::vector<std::uint32_t> cells;     // scratch of the rebuild: the cells of every object,
    std::vector<std::uint32_t> cells_end; // object i's are [cells_end[i-1], cells_end[i])
  };

  // A line's events match only inside a thin band along its normal: the
  // normal coordinate u . e within [lo, hi] over the whole interval. Tested
  // before the exact test, without its division, it rejects most candidates.
  struct Band {
    double ux, uy, lo, hi;
  };

  void rebuild(const TrackerCore& core);
  Band line_band(const LineGeom& g, double max_distance) const;
  Band cluster_band(const ClusterGeom& g, double max_distance) const;
  bool band_meets_cell(const Band& b, int cx, int cy) const;
  // Appends the cells of the box that the band crosses.
  void cells_of(const Box& box, const Band& band, std::vector<std::uint32_t>& out) const;
  void sync(const TrackerCore& core);
  Box line_box(const LineGeom& g) const;
  Box cluster_box(const ClusterGeom& g) const;
  Box cell_box(double xlo, double ylo, double xhi, double yhi) const;
  void fill(Layer& layer);
  void add(Layer& layer, int index, const Box& box, const Band& band);

  SensorSize sensor_;
  int cols_, rows_;
  const TrackerCore* core_ = nullptr;
  std::uint64_t epoch_ = 0;
  bool built_ = false;
  Micros from_ = 0, to_ = 0;  // the interval the grid holds for, inclusive
  std::vector<LineGeom> line_geom_;
  std::vector<Band> line_band_;
  std::vector<ClusterGeom> cluster_geom_;
  std::vector<Band> cluster_band_;  // |k . (e - c)| < cluster_add_distance only inside it
  std::vector<int> candidates_;     // scratch of match(): the cell's objects whose band holds the event
  std::vector<std::uint32_t> passed_;  // scratch of commit() (for_each_passed)
  Layer lines_, clusters_;
  std::uint64_t indexed_queries_ = 0;
};

}  // namespace pltrack
