// Extension id_handover (parameters id_handover, handover_angle_deg,
// handover_distance_px, handover_age_us, handover_stale_us, and with
// handover_scene_motion also handover_scene_distance_px,
// handover_scene_age_us): a line that becomes ACTIVE inherits the ID of a
// line it continues instead of taking a new one.
//
// Candidates: lines with an ID deleted within handover_age_us (kept here,
// where they were at their last event, in the motion model they had then),
// and live lines with an ID that had no event for handover_stale_us (after
// a reversal the old line overshoots the edge and starves while the new one
// forms on the edge). A candidate matches when the directions are within
// the angle and the new line's midpoint, predicted back to the candidate's
// last event, lies within the distance of the candidate's line there and
// on its extent. With handover_scene_motion, a deleted line is also carried
// from its best snap to now by the scene's motion (scene_motion.hpp) and
// matched there, with a gate of its own, for handover_scene_age_us.
// Distances are compared in units of their gate; the nearest wins (ties:
// the lower ID). A live candidate whose ID moves on is deleted.
#pragma once

#include <cstdint>
#include <vector>

#include "tracker/extensions/scene_motion.hpp"
#include "tracker/objects.hpp"

namespace pltrack {

struct Params;

class IdHandover {
 public:
  explicit IdHandover(const Params& p);

  bool on() const { return on_; }
  // A line with an ID is deleted at a check (not as degenerate).
  void remember(const Line& l, Micros now, const Params& p);
  // Before the IDs of a check are given: forgets what is too old.
  void expire(Micros now, const Params& p);
  // The ID `fresh` (just ACTIVE, without an ID) continues, or -1. `taken`
  // (by line index) marks the live donors whose ID moved on: the caller
  // deletes them.
  std::int64_t take(const Line& fresh, const std::vector<Line>& lines, Micros now, std::vector<bool>& taken,
                    const SceneMotion& scene, const Params& p);

 private:
  struct LostLine {
    std::int64_t id = -1;
    Point2 at;              // midpoint at last_event_t
    double dx = 1, dy = 0;  // unit direction
    double ux = 0, uy = 1;  // unit normal
    double length = 0;
    Micros last_event_t = 0;
    Micros lost_t = 0;
    SceneSnap snap;  // what the scene's motion carries
  };
  bool on_ = false;
  double cos_angle_ = 1;
  std::vector<LostLine> lost_;
};

}  // namespace pltrack
