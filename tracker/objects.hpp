// The tracked objects: clusters (groups of events not yet a line) and lines.
#pragma once

#include <cstdint>

#include "tracker/event_set.hpp"
#include "tracker/geometry.hpp"
#include "tracker/match.hpp"

namespace pltrack {

enum class LineState : std::uint8_t { Initializing = 0, Hibernated = 1, Active = 2 };  // ordered by "more advanced"

const char* state_name(LineState s);

struct Line {
  std::int64_t key = 0;  // creation index, stable: what labels name
  std::int64_t id = -1;  // track ID, given once the line is ACTIVE (spec §8.4)
  LineState state = LineState::Initializing;
  EventSet events;
  PlaneFit fit;
  LineGeom geom;  // derived from fit and state; what the match step reads
  Micros promotion_t = 0;
  Micros last_event_t = 0;
  Micros hibernation_start = 0;
  bool dirty = false;  // events changed since the last fit
  // Flanks (params.flank_px): the unmatched events beside the line since the
  // last check (for an INITIALIZING line: since its promotion), per side of
  // its canonical normal (count, sum of offsets), and the events it received
  // meanwhile (a HIBERNATED line's too: hibernated_max_flank); and the shift
  // of its reported midpoint along that normal (centre_correction).
  double flank_n[2] = {0, 0};
  double flank_sum[2] = {0, 0};
  double own_n = 0;
  double centre_shift = 0;

  // ID hand-over through the scene's motion (params.handover_scene_motion):
  // the longest fit the line had while tracked, in the current and the
  // previous window of kSnapWindowUs: where a lost line is carried from (its
  // last fits, as it shrinks or starves, are poor).
  struct Snap {
    double x = 0, y = 0;    // midpoint at t
    double dx = 1, dy = 0;  // unit direction
    double length = 0;
    Micros t = 0;
    bool valid = false;
  };
  Snap snap_cur, snap_prev;
  Micros snap_window_start = 0;
};

struct Cluster {
  std::int64_t key = 0;  // creation index, stable
  EventSet events;
  LineFit2 fit;
  ClusterGeom geom;
  bool alive = true;  // false once merged, promoted or discarded (removed at the next tick)
  bool dirty = false;
};

struct Params;
LineGeom make_line_geom(const PlaneFit& fit, LineState state, Micros origin, const Params& params);

}  // namespace pltrack
