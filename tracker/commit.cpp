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

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The parameters, checked before anything is derived from them.
const Params& validated(const Params& p) {
  p.validate();
  return p;
}

MergeRule merge_rule_of(const Params& p) {
  return {std::cos(p.line_merge_angle_deg * kDeg), p.line_merge_distance_px, p.line_merge_gap_px};
}

}  // namespace

TrackerCore::TrackerCore(SensorSize sensor, const Params& params, TrackerObserver* observer)
    : sensor_(sensor), params_(validated(params)), observer_(observer),
      label_observer_(observer && observer->wants_labels() ? observer : nullptr), chain_params_(ChainParams::from(params)),
      cos_cluster_merge_(std::cos(params.cluster_merge_angle_deg * kDeg)), merge_rule_(merge_rule_of(params)),
      trim_max_empty_(static_cast<int>(std::floor(params.trim_gap_px / params.bin_px))), unassigned_(sensor),
      ext_(sensor, params, merge_rule_) {
  chain_.reserve(static_cast<std::size_t>(params.chain_max_events));
}

void TrackerCore::label(Label l, std::int64_t object) {
  ++counts_.by_label[static_cast<int>(l)];
  if (label_observer_) label_observer_->on_label(counts_.events, l, object);
  ++counts_.events;
}

void TrackerCore::commit_rejected(const Event&) { label(Label::Filtered, -1); }

void TrackerCore::label_run(Label l, std::uint64_t n) {
  if (label_observer_) {
    for (std::uint64_t i = 0; i < n; ++i) label(l, -1);
    return;
  }
  counts_.by_label[static_cast<int>(l)] += n;
  counts_.events += n;
}

void TrackerCore::commit_rejected_run(std::uint64_t n) { label_run(Label::Filtered, n); }

void TrackerCore::commit_shed_run(std::uint64_t n) { label_run(Label::Dropped, n); }

void TrackerCore::commit_filtered(const Event& e, const MatchVerdict& v) {
  if (v.line_matches == 1) {
    join_line(v.line, e);
  } else if (v.line_matches >= 2) {
    label(Label::Dropped, -1);  // ambiguous: joins nothing, not stored as unassigned
  } else {
    ext_.on_unmatched_event(e, lines_, epoch_);
    if (v.n_clusters > 0) {
      join_clusters(e, v);
    } else {
      grow_cluster(e);
    }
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
  ext_.on_line_event(l);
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
      absorb_promotion(a, c, t);
      return;
    }
    if (Line* a = ext_.birth_join(fresh, b, lines_, t)) {
      absorb_promotion(*a, c, t);
      return;
    }
  }
  fresh.key = next_line_key_++;
  fresh.events = std::move(c.events);
  c.events = EventSet();
  lines_.push_back(std::move(fresh));
  ++counts_.lines_created;
}

// A promotion that an existing line takes: the line receives the cluster's
// events at once (its fit waits for the next refit tick).
void TrackerCore::absorb_promotion(Line& into, Cluster& c, Micros t) {
  into.events.merge_from(c.events);
  into.last_event_t = t;
  into.dirty = true;
  c.events = EventSet();
  ++counts_.promotions_merged;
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
