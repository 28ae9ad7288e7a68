// What the extensions keep per line (docs/algorithm.md, "Presets"). The
// spec's tracker (preset paper) neither reads nor writes any of it: a Line's
// own members are the spec's state, `Line::ext` is everything else.
#pragma once

#include "core/events.hpp"

namespace pltrack {

// flanks.hpp: the events that matched no line and lay just beside this one
// since the last check (an INITIALIZING line: since its promotion), per
// side of its canonical normal (count, sum of offsets), and the events the
// line received meanwhile.
struct FlankCounts {
  double n[2] = {0, 0};
  double sum[2] = {0, 0};
  double own = 0;
};

// scene_motion.hpp: a fit of the line while it was tracked, where a lost
// line is carried from by the scene's motion (its last fits, as it shrinks
// or starves, are poor).
struct SceneSnap {
  double x = 0, y = 0;    // midpoint at t
  double dx = 1, dy = 0;  // unit direction
  double length = 0;
  Micros t = 0;
  bool valid = false;
};

struct LineExtras {
  FlankCounts flanks;
  // centre_correction.hpp: the shift of the reported midpoint along the
  // line's canonical normal (wide lines).
  double centre_shift = 0;
  // scene_motion.hpp: the longest fit in the current and the previous
  // window of SceneMotion::kSnapWindowUs.
  SceneSnap snap_cur, snap_prev;
  Micros snap_window_start = 0;
};

}  // namespace pltrack
