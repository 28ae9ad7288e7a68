// Extension clutter_max_flank: texture at initialization. A line in textured
// ground has unmatched events on both sides, a line against the sky (or a
// wide line, with its other edge on one side) does not. An INITIALIZING
// line whose sparser flank (flanks.hpp) held more than clutter_max_flank
// events per event it received during its initialization is deleted
// instead of becoming ACTIVE. 0: off.
#pragma once

#include "tracker/extensions/flanks.hpp"

namespace pltrack {

inline bool lies_in_texture(const Line& l, double clutter_max_flank) {
  return clutter_max_flank > 0 && sparser_flank_above(l, clutter_max_flank);
}

}  // namespace pltrack
