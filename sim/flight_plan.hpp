// Camera motion plans: sequences of smooth moves, turns and pauses (as in
// inspection flights), and smooth random wandering (for busy scenes).
#pragma once

#include <vector>

#include "sim/motion.hpp"
#include "sim/random.hpp"

namespace pltrack::sim {

struct MovePlan {
  double duration_s = 60;
  double range_px = 70;       // the position stays in [-range, range]
  double speed_px_s = 80;     // peak speed of a move (each move: 0.6..1 of it)
  double move_min_px = 40;    // shortest move
  double pause_prob = 0.5;    // probability that a move ends in a pause (else the camera turns at once)
  double pause_min_s = 0.3;
  double pause_max_s = 0.8;
  double roll_rad = 0;        // roll drifts to a new random value in [-roll, roll] during each move
};

struct Pause {
  double start_s, end_s;
};

struct PlannedMoves {
  Curve position;  // px along the move axis
  Curve roll;      // rad
  std::vector<Pause> pauses;
};

// Each move starts and ends at rest (cubic ease: peak speed 1.5 x mean), so
// the camera slows down smoothly before each turn or pause; the very first
// move starts already under way. Covers at least [0, duration].
PlannedMoves plan_moves(const MovePlan& plan, Rng& rng);

// Smooth random wandering of one coordinate in [-range, range]: keys about
// every 1.5 range / speed seconds, Catmull-Rom slopes (never stops).
Curve plan_wander(double duration_s, double range_px, double speed_px_s, Rng& rng);

}  // namespace pltrack::sim
