// The tracked objects: clusters (groups of events not yet a line) and lines.
#pragma once

#include <cstdint>

#include "tracker/event_set.hpp"
#include "tracker/extensions/line_extras.hpp"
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
  // The extensions' state of this line (tracker/extensions/): nothing the
  // spec's rules read.
  LineExtras ext;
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
