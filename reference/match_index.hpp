// A spatial index for the match step: a uniform grid over the sensor that
// lists, per cell, the lines and clusters an event in that cell could match
// during the current tick interval. Geometry is frozen between ticks and
// objects are only appended there (never moved or removed), so the index is
// rebuilt once per tick and objects created since are scanned directly.
// The exact rule functions decide every candidate, in ascending index order,
// so the verdict is the one match_event gives; the index only skips objects
// that cannot match. The per-event cost then follows the objects near the
// event, not all of them.
#pragma once

#include <cstdint>
#include <vector>

#include "core/events.hpp"
#include "tracker/tracker_core.hpp"

namespace pltrack {

// Cell lists in one array (compressed rows): rebuilt without allocation
// once the arrays have grown to the usual size.
struct CellLists {
  std::vector<std::uint32_t> start;  // cells + 1 offsets into items
  std::vector<int> items;            // object indices, ascending within a cell
};

class MatchIndex {
 public:
  // min_objects: below it a plain scan is used (tests pass 0 to use the grid always).
  explicit MatchIndex(SensorSize sensor, std::size_t min_objects = kMinObjects);

  // Equal to match_event(core, e, matches) for every event and state.
  MatchVerdict match(const TrackerCore& core, const Event& e, std::vector<int>& matches);

  // Below this many objects a plain scan is cheaper than a rebuild.
  static constexpr std::size_t kMinObjects = 8;
  static constexpr int kCellPx = 16;

  // Queries answered from the grid (not by the full scan): for tests and benchmarks.
  std::uint64_t indexed_queries() const { return indexed_queries_; }

 private:
  struct Box {
    int cx0, cy0, cx1, cy1;  // inclusive cell range; cx0 > cx1: in no cell
  };
  void rebuild(const TrackerCore& core);
  Box cell_box(double xlo, double ylo, double xhi, double yhi) const;
  void fill(CellLists& lists, const std::vector<Box>& boxes);

  SensorSize sensor_;
  std::size_t min_objects_;
  int cols_, rows_;
  const TrackerCore* core_ = nullptr;
  std::uint64_t epoch_ = 0;
  bool built_ = false;
  bool use_grid_ = false;
  Micros from_ = 0, to_ = 0;  // the interval the index holds for, inclusive
  std::size_t lines_indexed_ = 0, clusters_indexed_ = 0;
  CellLists lines_, clusters_;
  std::vector<Box> boxes_;  // scratch
  std::uint64_t indexed_queries_ = 0;
};

}  // namespace pltrack
