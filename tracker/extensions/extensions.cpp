#include "tracker/extensions/extensions.hpp"

namespace pltrack {

Extensions::Extensions(SensorSize sensor, const Params& params, const MergeRule& merge)
    : p_(params),
      merge_(merge),
      flanks_(FlankRule::from(params)),
      centre_(CentreRule::from(params)),
      crossings_(CrossingRule::from(params, merge.cos_angle)),
      motion_(MotionModel::from(params)),
      stall_(StallRule::from(params)),
      merge_evidence_(MergeEvidenceRule::from(params)),
      scene_on_((params.id_handover && params.handover_scene_motion) || params.hibernation_scene_density > 0),
      scene_(sensor, params),
      handover_(params) {}

void Extensions::end_check(Micros now, std::vector<Line>& lines) const {
  if (!flanks_.on) return;
  // Lines without an ID (INITIALIZING) keep counting until their activation
  // (clutter_max_flank reads their counts there).
  for (Line& l : lines) {
    if (l.id < 0) continue;
    update_centre_shift(centre_, l, now);
    reset_flanks(l);
  }
}

}  // namespace pltrack
