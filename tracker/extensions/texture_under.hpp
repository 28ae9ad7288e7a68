// Extension hibernated_max_flank (parameters hibernated_max_flank,
// hibernated_min_flank): texture under a hibernated line. A hibernated line
// stands still at its last place. Where it was texture (a stroke or an edge
// of the ground that the tracker took for a line), the ground moving on
// fires inside its band and on both sides of it alike, and the line wakes
// again and again; a true line that moves on fires on one side of it only.
// A HIBERNATED line whose sparser flank (flanks.hpp) held more than
// hibernated_max_flank events per event of its own in the check interval
// that ends now, and at least hibernated_min_flank, is deleted. Not while
// the scene's motion is slow across the line (scene_motion.hpp): at the
// turns of a wandering camera in a dense scene the lines around fire on
// both sides of a still line. 0: off.
#pragma once

#include "tracker/extensions/flanks.hpp"
#include "tracker/extensions/scene_motion.hpp"
#include "tracker/params.hpp"

namespace pltrack {

inline bool texture_under(const Line& l, Micros now, const Params& p, const SceneMotion& scene) {
  if (!(p.hibernated_max_flank > 0) || scene.slow_across(l, now)) return false;
  return sparser_flank(l) >= p.hibernated_min_flank && sparser_flank_above(l, p.hibernated_max_flank);
}

}  // namespace pltrack
