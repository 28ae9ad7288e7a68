// The match step (spec §4, §5) of one event against a frozen copy of the
// tracker's lines and clusters, found through a grid of candidate lists.
// Worker threads read only this copy, never the tracker, so the commit may
// change the tracker while they run. The tests are the reference's own double
// functions (line_matches, cluster_matches); the grid only skips objects that
// cannot match, with margins far above the double rounding of the tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/events.hpp"
#include "tracker/match.hpp"
#include "tracker/tracker_core.hpp"

namespace pltrack {

// One event's verdict against the copy, self-contained (no shared list, so a
// worker can publish it event by event while the committer reads earlier ones).
struct SnapVerdict {
  static constexpr int kInline = 6;
  std::int32_t line = -1;          // the first matching line, when line_matches >= 1
  std::int16_t line_matches = 0;   // saturated at 2
  std::int16_t n_clusters = 0;     // matching clusters when line_matches == 0; kInline + 1: more than kInline
  std::int32_t clusters[kInline];  // the first min(n_clusters, kInline) of them, ascending
  bool clusters_complete() const { return n_clusters <= kInline; }
};

class MatchGrid {
 public:
  MatchGrid(SensorSize sensor, const Params& params, int cell_px = 16);

  // Copies every line and every live cluster of core, for events with
  // times in [t0, t1] (the lines move with time).
  void build(const TrackerCore& core, Micros t0, Micros t1);

  // How many of core's lines / clusters the copy holds: [0, lines()), [0, clusters()).
  std::size_t lines() const { return lines_.size(); }
  std::size_t clusters() const { return clusters_.size(); }
  bool covers(Micros t) const { return t >= t0_ && t <= t1_; }

  // Lines in index order (count saturated at 2, the first index); when none
  // matches, the matching clusters (alive at build time) in ascending order.
  SnapVerdict match(const Event& e) const {
    SnapVerdict v;
    match(e, v);
    return v;
  }
  // The same, written into v in place: a verdict returned by value and
  // copied as a whole (16-byte moves over fields just written one by one)
  // stalled the committer on store forwarding.
  void match(const Event& e, SnapVerdict& v) const;
  // Every matching cluster, ascending, into `out`: for verdicts with more
  // than kInline of them.
  void matching_clusters(const Event& e, std::vector<int>& out) const;

  // For objects created after build(): the cells in which an event of
  // [t0, t1] can match them (the regions the copy's objects get), appended
  // to `out`. None for a line that cannot match or an invalid cluster.
  void line_cells(const LineGeom& g, std::vector<std::uint32_t>& out) const;
  void cluster_cells(const ClusterGeom& g, std::vector<std::uint32_t>& out) const;
  std::size_t cells() const { return static_cast<std::size_t>(grid_w_) * static_cast<std::size_t>(grid_h_); }
  std::size_t cell(const Event& e) const { return cell_of(e); }

 private:
  // What can match an object: a box and a slab lo <= u . p <= hi.
  struct Region {
    double x0, x1, y0, y1;
    double ux, uy, lo, hi;
    bool everywhere;
  };
  // The slab of a line's region, tested before line_matches (no division):
  // it rejects most candidates of a cell. Everywhere: 0 . p = 0 in (-inf, inf).
  struct Band {
    double ux, uy, lo, hi;
  };
  struct Hit {
    std::uint32_t cell;
    std::int32_t object;
  };
  // Candidate lists in compressed rows: cell c holds items[begin[c], begin[c + 1]).
  struct Cells {
    std::vector<std::uint32_t> begin;
    std::vector<std::int32_t> items;
  };
  Region line_region(const LineGeom& g) const;
  Region cluster_region(const ClusterGeom& g) const;
  void cover(const Region& r, std::int32_t object, std::vector<Hit>& out) const;
  void index(std::vector<Hit>& hits, Cells& cells) const;
  template <class Sink>
  void for_matching_clusters(const Event& e, std::size_t cell, Sink&& sink) const;
  // By table (events lie on the sensor): the two integer divisions were a
  // tenth of a match.
  std::size_t cell_of(const Event& e) const { return row_of_y_[e.y] + column_of_x_[e.x]; }

  SensorSize sensor_;
  double line_distance_, cluster_distance_;
  int cell_px_, grid_w_, grid_h_;
  std::vector<std::uint32_t> column_of_x_, row_of_y_;  // x / cell_px_; (y / cell_px_) * grid_w_
  Micros t0_ = 0, t1_ = -1;
  std::vector<LineGeom> lines_;
  std::vector<Band> bands_;  // by line
  std::vector<ClusterGeom> clusters_;
  Cells line_cells_, cluster_cells_;
  std::vector<Hit> hits_;
};

}  // namespace pltrack
