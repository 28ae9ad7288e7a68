// Extension hibernation_scene_density (parameters hibernation_scene_density,
// hibernation_scene_speed_px_s): lines the scene stops. An event camera sees
// a line only while it moves across itself. Where the scene's motion across
// a line slows (the turn of a wandering camera, or a camera moving along
// the line), the line's events fade, and the trim (§8.2) cuts them apart and
// deletes the line before the spec's density says to hibernate. While the
// scene's common motion (scene_motion.hpp, at the last check) moves a line
// across itself slower than hibernation_scene_speed_px_s, few events are
// what to expect: the line hibernates below hibernation_scene_density
// events per px instead of hibernation_density, and wakes above it. Where
// the motion is unknown, the spec's density holds. 0: off.
#pragma once

#include "tracker/extensions/scene_motion.hpp"
#include "tracker/params.hpp"

namespace pltrack {

// The density (events per px within hibernation_window_us) below which `l`
// hibernates at `now` (§7).
inline double hibernation_density(const Line& l, Micros now, const Params& p, const SceneMotion& scene) {
  const bool slow = p.hibernation_scene_density > 0 && scene.slow_across(l, now);
  return slow ? p.hibernation_scene_density : p.hibernation_density;
}

}  // namespace pltrack
