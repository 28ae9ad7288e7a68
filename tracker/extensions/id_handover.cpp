#include "tracker/extensions/id_handover.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tracker/params.hpp"

namespace pltrack {

IdHandover::IdHandover(const Params& p)
    : on_(p.id_handover), cos_angle_(std::cos(p.handover_angle_deg * (std::numbers::pi / 180.0))) {}

void IdHandover::remember(const Line& l, Micros now, const Params& p) {
  if (!on_ || l.fit.degenerate) return;
  // Where the line was at its last event, moving as its fit says (also for a
  // hibernated line, whose match geometry stands still at the centroid).
  const LineGeom moving = make_line_geom(l.fit, LineState::Active, l.events.origin(), p);
  LostLine d;
  d.id = l.id;
  d.at = line_midpoint(moving, l.last_event_t);
  d.dx = l.fit.dx;
  d.dy = l.fit.dy;
  d.ux = moving.ux;
  d.uy = moving.uy;
  d.length = l.fit.length;
  d.last_event_t = l.last_event_t;
  d.lost_t = now;
  const SceneSnap& cur = l.ext.snap_cur;
  const SceneSnap& prev = l.ext.snap_prev;
  d.snap = prev.valid && (!cur.valid || prev.length > cur.length) ? prev : cur;
  lost_.push_back(d);
}

void IdHandover::expire(Micros now, const Params& p) {
  const Micros max_age = p.handover_scene_motion ? std::max(p.handover_age_us, p.handover_scene_age_us) : p.handover_age_us;
  std::erase_if(lost_, [&](const LostLine& d) { return now - d.lost_t > max_age; });
}

std::int64_t IdHandover::take(const Line& fresh, const std::vector<Line>& lines, Micros now, std::vector<bool>& taken,
                              const SceneMotion& scene, const Params& p) {
  if (fresh.fit.degenerate) return -1;
  double best = 1.0;
  std::int64_t best_id = -1;
  std::ptrdiff_t best_live = -1, best_lost = -1;
  const auto consider = [&](std::int64_t id, const Point2& at, double dx, double dy, double ux, double uy, double length,
                            Micros t_ref, double gate) {
    if (!directions_within(fresh.fit.dx, fresh.fit.dy, dx, dy, cos_angle_)) return false;
    const Point2 m = line_midpoint(fresh.geom, t_ref);
    const double across = std::fabs(ux * (m.x - at.x) + uy * (m.y - at.y)) / gate;
    const double along = std::fabs(dx * (m.x - at.x) + dy * (m.y - at.y));
    if (along > (length + fresh.fit.length) / 2 + p.line_reach_px) return false;
    if (across < best || (across == best && best_id >= 0 && id < best_id)) {
      best = across;
      best_id = id;
      return true;
    }
    return false;
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const Line& d = lines[i];
    if (&d == &fresh || taken[i] || d.id < 0 || d.fit.degenerate) continue;
    if (now - d.last_event_t < p.handover_stale_us) continue;
    const LineGeom moving = make_line_geom(d.fit, LineState::Active, d.events.origin(), p);
    if (consider(d.id, line_midpoint(moving, d.last_event_t), d.fit.dx, d.fit.dy, moving.ux, moving.uy, d.fit.length,
                 d.last_event_t, p.handover_distance_px)) {
      best_live = static_cast<std::ptrdiff_t>(i);
      best_lost = -1;
    }
  }
  for (std::size_t k = 0; k < lost_.size(); ++k) {
    const LostLine& d = lost_[k];
    bool better = now - d.lost_t <= p.handover_age_us &&
                  consider(d.id, d.at, d.dx, d.dy, d.ux, d.uy, d.length, d.last_event_t, p.handover_distance_px);
    if (p.handover_scene_motion && now - d.lost_t <= p.handover_scene_age_us) {
      // Also where the scene's motion has carried it by now.
      Point2 at;
      double dx = 0, dy = 0;
      if (scene.carry(d.snap, now, at, dx, dy) && consider(d.id, at, dx, dy, -dy, dx, d.snap.length, now, p.handover_scene_distance_px)) {
        better = true;
      }
    }
    if (better) {
      best_lost = static_cast<std::ptrdiff_t>(k);
      best_live = -1;
    }
  }
  if (best_live >= 0) taken[static_cast<std::size_t>(best_live)] = true;
  if (best_lost >= 0) lost_.erase(lost_.begin() + best_lost);
  return best_id;
}

}  // namespace pltrack
