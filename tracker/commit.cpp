// The sequential commit (spec §4-§6, §9): applies the verdicts of one event
// to the tracker state. Only this code changes lines and clusters between
// ticks, and it runs once per event in stream order, for both backends.
#include <cmath>
#include <numbers>

#include "tracker/line_merge.hpp"
#include "tracker/tracker_core.hpp"

namespace pltrack {

const char* label_name(Label l) {
  switch (l) {
    case Label::Filtered: return "filtered";
    case Label::Dropped: return "dropped";
    case Label::Line: return "line";
    case Label::Cluster: return "cluster";
    case Label::Unassigned: return "unassigned";
  }
  return "?";
}

TrackerCore::TrackerCore(SensorSize sensor, const Params& params, TrackerObserver* observer)
    : sensor_(sensor), params_(params), observer_(observer),
      label_observer_(observer && observer->wants_labels() ? observer : nullptr), chain_params_(ChainParams::from(params)),
      unassigned_(sensor) {
  params_.validate();
  const double deg = std::numbers::pi / 180.0;
  cos_cluster_merge_ = std::cos(params.cluster_merge_angle_deg * deg);
  merge_rule_ = {std::cos(params.line_merge_angle_deg * deg), params.line_merge_distance_px, params.line_merge_gap_px};
  trim_max_empty_ = static_cast<int>(std::floor(params.trim_gap_px / params.bin_px));
  cos_handover_ = std::cos(params.handover_angle_deg * deg);
  motion_.rotation = params.motion_rotation;
  motion_.acceleration = params.motion_acceleration;
  motion_.min_events = params.motion_min_events;
  motion_.min_span_us = params.motion_min_span_us;
  motion_.max_turn_rad = params.motion_max_turn_deg * deg;
  motion_.max_shift_px = params.motion_max_shift_px;
  motion_.min_t = params.motion_min_t;
  flanks_ = params.centre_correction || params.clutter_max_flank > 0 || params.init_retry_us > 0 ||
            params.hibernated_max_flank > 0;
  chain_.reserve(static_cast<std::size_t>(params.chain_max_events));
}

void TrackerCore::label(Label l, std::int64_t object) {
  ++counts_.by_label[static_cast<int>(l)];
  if (label_observer_) label_observer_->on_label(counts_.events, l, object);
  ++counts_.events;
}

void TrackerCore::commit_rejected(const Event&) { label(Label::Filtered, -1); }

void TrackerCore::commit_rejected_run(std::uint64_t n) {
  if (n == 0) return;
  if (label_observer_) {
    for (std::uint64_t i = 0; i < n; ++i) label(Label::Filtered, -1);
    return;
  }
  counts_.by_label[static_cast<int>(Label::Filtered)] += n;
  counts_.events += n;
}

void TrackerCore::commit_filtered(const Event& e, const MatchVerdict& v) {
  if (v.line_matches == 1) {
    join_line(v.line, e);
  } else if (v.line_matches >= 2) {
    label(Label::Dropped, -1);  // ambiguous: joins nothing, not stored as unassigned
  } else {
    if (flanks_) note_flank(e);
    if (v.n_clusters > 0) {
      join_clusters(e, v);
    } else {
      grow_cluster(e);
    }
  }
}

// Extensions centre_correction, clutter_max_flank, init_retry_us,
// hibernated_max_flank: an event that matched no line, counted beside every
// line whose band it misses by at most flank_px
// (within the line's reach along it), on its side of the line's canonical
// normal (the normal's sign follows the motion, the canonical one does not).
// Lines with an ID only, unless the clutter rule or the initialization
// retry also needs the INITIALIZING ones.
void TrackerCore::note_flank(const Event& e) {
  const double flank = params_.line_add_distance_px + params_.flank_px;
  const bool all = params_.clutter_max_flank > 0 || params_.init_retry_us > 0;
  for (Line& l : lines_) {
    if ((l.id < 0 && !all) || !l.geom.matchable) continue;
    const Point2 m = line_midpoint(l.geom, e.t);
    const double ex = e.x - m.x, ey = e.y - m.y;
    const bool flip = l.geom.uy < 0 || (l.geom.uy == 0 && l.geom.ux < 0);
    const double a = (flip ? -1.0 : 1.0) * (l.geom.ux * ex + l.geom.uy * ey);
    const double abs_a = a < 0 ? -a : a;
    if (!(abs_a >= params_.line_add_distance_px && abs_a < flank)) continue;
    if (!(ex * ex + ey * ey < l.geom.reach * l.geom.reach)) continue;
    const int side = a < 0 ? 0 : 1;
    l.flank_n[side] += 1;
    l.flank_sum[side] += a;
  }
}

void TrackerCore::join_line(int index, const Event& e) {
  Line& l = lines_[static_cast<std::size_t>(index)];
  // Unsummed: the line's sums take its new events in one pass when next
  // read (its refit, in the ticks' per-line loop), the same integers as
  // event by event, without a read-modify-write of the sums per event (the
  // 60 s flight's whole run 5 % faster on the reference backend, 9 % on tbb).
  l.events.push_back_unsummed({e.t, static_cast<std::int16_t>(e.x), static_cast<std::int16_t>(e.y)});
  l.last_event_t = e.t;
  l.dirty = true;
  if (flanks_) l.own_n += 1;
  label(Label::Line, l.key);
}

void TrackerCore::join_clusters(const Event& e, const MatchVerdict& v) {
  // The event joins the first-created matching cluster; the other matching
  // clusters whose lines are within the merge angle of its line merge into it.
  const int target = v.clusters[0];
  Cluster& c = clusters_[static_cast<std::size_t>(target)];
  c.events.push_back({e.t, static_cast<std::int16_t>(e.x), static_cast<std::int16_t>(e.y)});
  c.dirty = true;
  for (int i = 1; i < v.n_clusters; ++i) {
    Cluster& o = clusters_[static_cast<std::size_t>(v.clusters[i])];
    if (!o.alive) continue;
    if (directions_within(c.geom.dx, c.geom.dy, o.geom.dx, o.geom.dy, cos_cluster_merge_)) {
      c.events.merge_from(o.events);
      o.alive = false;
      o.events = EventSet();
    }
  }
  label(Label::Cluster, c.key);
  if (static_cast<int>(c.events.size()) > params_.promotion_min_events && c.fit.valid &&
      c.fit.length >= params_.promotion_min_length_px) {
    try_promotion(target, e.t);
  }
}

void TrackerCore::try_promotion(int cluster_index, Micros t) {
  Cluster& c = clusters_[static_cast<std::size_t>(cluster_index)];
  c.alive = false;  // whatever happens, the cluster ends here
  const PlaneFit fit = fit_plane(c.events.moments(), params_.degenerate_normal_xy);
  if (!(fit.lambda_min < params_.promotion_eigenvalue)) {
    ++counts_.promotions_failed;  // not planar: its events are discarded
    c.events = EventSet();
    return;
  }
  Line fresh;
  fresh.state = LineState::Initializing;
  fresh.fit = fit;
  fresh.geom = make_line_geom(fit, fresh.state, c.events.origin(), params_);
  fresh.promotion_t = t;
  fresh.last_event_t = t;
  if (!fit.degenerate) {
    // An existing line that the new one would merge with takes its events now.
    LineShape b = line_shape(fresh, t);
    bool b_measured = false;
    for (Line& a : lines_) {
      if (a.fit.degenerate) continue;
      LineShape sa = line_shape(a, t);
      if (!lines_aligned(sa, b, merge_rule_)) continue;
      if (!lines_overlap(sa, b)) {
        // Extents only for the few aligned candidates: they cost a pass over the events.
        if (!b_measured) measure_extent(b, c.events);
        b_measured = true;
        measure_extent(sa, a.events);
        if (!lines_end_to_end(sa, b, merge_rule_)) continue;
      }
      a.events.merge_from(c.events);
      a.last_event_t = t;
      a.dirty = true;
      c.events = EventSet();
      ++counts_.promotions_merged;
      return;
    }
    if (params_.birth_join_distance_px > 0) {
      // A duplicate in the making: after a reversal the old line's model
      // overshoots the edge, and the edge's events start a second line
      // beside it. Joining gives the old line the edge's events back, so
      // its next fit follows the edge and it keeps its ID.
      const MergeRule band{merge_rule_.cos_angle, params_.birth_join_distance_px, merge_rule_.max_gap};
      for (Line& a : lines_) {
        if (a.fit.degenerate || a.state == LineState::Initializing) continue;
        const LineShape sa = line_shape(a, t);
        if (!lines_aligned(sa, b, band) || !lines_overlap(sa, b)) continue;
        const double dv = (fresh.geom.mvx - a.geom.mvx) * sa.ux + (fresh.geom.mvy - a.geom.mvy) * sa.uy;  // px/ms
        if (std::fabs(dv) * 1000.0 < params_.birth_join_min_dv_px_s) continue;
        a.events.merge_from(c.events);
        a.last_event_t = t;
        a.dirty = true;
        c.events = EventSet();
        ++counts_.promotions_merged;
        return;
      }
    }
  }
  fresh.key = next_line_key_++;
  fresh.events = std::move(c.events);
  c.events = EventSet();
  lines_.push_back(std::move(fresh));
  ++counts_.lines_created;
}

void TrackerCore::grow_cluster(const Event& e) {
  grow_chain(unassigned_, e, chain_params_, chain_);
  if (!chain_is_straight(chain_, chain_params_)) {
    unassigned_.set(e.p, e.x, e.y, e.t);
    label(Label::Unassigned, -1);
    return;
  }
  Cluster c;
  c.key = next_cluster_key_++;
  c.events = EventSet(e.t);
  for (const ChainCell& cell : chain_) {
    c.events.insert_unsorted({cell.t, static_cast<std::int16_t>(cell.x), static_cast<std::int16_t>(cell.y)});
  }
  c.fit = fit_line2(c.events.moments());
  c.geom = make_cluster_geom(c.fit, params_);
  // The chain's cells and their neighbours leave the unassigned surface.
  for (const ChainCell& cell : chain_) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (sensor_.contains(cell.x + dx, cell.y + dy)) unassigned_.set(e.p, cell.x + dx, cell.y + dy, kNever);
      }
    }
  }
  label(Label::Cluster, c.key);
  clusters_.push_back(std::move(c));
  ++counts_.clusters_created;
}

}  // namespace pltrack
