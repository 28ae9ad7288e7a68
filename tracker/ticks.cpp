// The time grid (spec §2) and what runs on it: geometry refresh with the
// hibernation switch (§7) at every refit tick, periodic checks (§8) at every
// check tick, in the spec's order of steps. Only here (and in
// line_checks.cpp, line_ids.cpp) do existing objects change their geometry.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "tracker/tracker_core.hpp"

namespace pltrack {
namespace {

Micros floor_div(Micros a, Micros b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0)) ? 1 : 0); }

// each_line's work of a plane fit, in events visited (ParallelLoop::min_work).
constexpr std::uint64_t kFitWork = 512;
// ... and of a cluster's line fit (2-D, from its moments: about a quarter).
constexpr std::uint64_t kClusterFitWork = 128;

}  // namespace

void TrackerCore::set_parallel_loop(ParallelLoop* loop) {
  loop_ = loop;
  line_scratch_.resize(static_cast<std::size_t>(loop != nullptr ? std::max(1, loop->slots()) : 1));
}

void TrackerCore::each_line(std::uint64_t work, const std::function<void(LineScratch&, std::size_t)>& body) {
  each_index(lines_.size(), work, body);
}

void TrackerCore::each_index(std::size_t n, std::uint64_t work, const std::function<void(LineScratch&, std::size_t)>& body) {
  if (loop_ == nullptr || n < 2 || work < loop_->min_work()) {
    for (std::size_t i = 0; i < n; ++i) body(line_scratch_[0], i);
    return;
  }
  loop_->run(n, [&](int slot, std::size_t begin, std::size_t end) {
    LineScratch& s = line_scratch_.at(static_cast<std::size_t>(slot));
    for (std::size_t i = begin; i < end; ++i) body(s, i);
  });
}

void TrackerCore::advance_to(Micros t) {
  if (!anchored_) {
    t0_ = floor_div(t, params_.refit_interval_us) * params_.refit_interval_us;
    next_tick_ = t0_ + params_.refit_interval_us;  // the tick at t0 itself would see an empty tracker
    anchored_ = true;
  }
  while (next_tick_ <= t) {
    run_tick(next_tick_);
    next_tick_ += params_.refit_interval_us;
  }
}

void TrackerCore::finish() {
  if (!anchored_ || !params_.flush_final_check) return;
  Micros t = next_tick_;
  while ((t - t0_) % params_.check_interval_us != 0) t += params_.refit_interval_us;
  advance_to(t);
}

void TrackerCore::run_tick(Micros t) {
  ++counts_.ticks;
  ++epoch_;
  if ((t - t0_) % params_.check_interval_us == 0) {
    ++counts_.check_ticks;
    check(t);
  } else {
    refresh(t);
  }
}

void TrackerCore::refresh(Micros now) {
  std::uint64_t refits = 0;
  for (const Line& l : lines_) refits += l.dirty && l.events.size() >= 3;
  std::uint64_t cluster_refits = 0;
  for (const Cluster& c : clusters_) cluster_refits += c.alive && c.dirty;
  // density = recent events / length < threshold, written without a division.
  const Micros recent_after = now - params_.hibernation_window_us;
  // Each line's refit, hibernation switch and geometry read and write only
  // that line (the switch reads the new fit, the geometry the new state),
  // and each cluster's refit only that cluster: one pass of the loop, over
  // the lines, then the clusters.
  const std::size_t n_lines = lines_.size();
  each_index(n_lines + clusters_.size(), refits * kFitWork + cluster_refits * kClusterFitWork, [&](LineScratch&, std::size_t i) {
    if (i >= n_lines) {
      Cluster& c = clusters_[i - n_lines];
      if (!c.alive || !c.dirty) return;
      c.fit = fit_line2(c.events.moments());
      c.geom = make_cluster_geom(c.fit, params_);
      c.dirty = false;
      return;
    }
    Line& l = lines_[i];
    if (l.dirty && l.events.size() >= 3) {
      l.fit = fit_plane(l.events.moments(), params_.degenerate_normal_xy);
      ext_.adjust_fit(l, now);
    } else {
      ext_.adjust_idle(l, now);
    }
    l.dirty = false;
    if (params_.hibernation && l.state != LineState::Initializing) {
      const double recent = static_cast<double>(l.events.count_after(recent_after));
      const bool sparse = recent < ext_.hibernation_density(l, now) * l.fit.length;
      if (l.state == LineState::Active && sparse) {
        l.state = LineState::Hibernated;
        l.hibernation_start = now;
      } else if (l.state == LineState::Hibernated && !sparse) {
        l.state = LineState::Active;
      }
    }
    l.geom = make_line_geom(l.fit, l.state, l.events.origin(), params_);
  });
  compact_clusters();
}

void TrackerCore::compact_clusters() {
  std::erase_if(clusters_, [](const Cluster& c) { return !c.alive; });
}

// §8's steps, in its order.
void TrackerCore::check(Micros now) {
  ext_.begin_check(now, lines_);
  check_clusters(now);  // 1
  check_lines(now);     // 2
  merge_lines(now);     // 3
  assign_ids(now);      // 4
  refresh(now);         // 5
  ext_.end_check(now, lines_);
  emit_tracks(now);     // 6
}

void TrackerCore::check_clusters(Micros now) {
  for (Cluster& c : clusters_) {
    if (!c.alive) continue;
    if (c.events.drop_before(now - params_.cluster_cleanup_age_us) > 0) c.dirty = true;
    if (static_cast<int>(c.events.size()) < params_.cluster_min_events ||
        now - c.events.newest_t() > params_.cluster_deletion_age_us) {
      c.alive = false;
    }
  }
  compact_clusters();
}

void TrackerCore::emit_tracks(Micros now) {
  if (!observer_) return;
  for (const Line& l : lines_) {
    if (l.id < 0 && !(params_.output_initializing && l.state == LineState::Initializing)) continue;
    TrackRow r;
    r.t = now;
    r.id = l.id;
    r.state = l.state;
    const Point2 m = ext_.reported_midpoint(l, line_midpoint(l.geom, now));
    r.x = m.x;
    r.y = m.y;
    double theta = std::atan2(l.fit.dy, l.fit.dx);
    if (theta <= -std::numbers::pi / 2) theta += std::numbers::pi;
    if (theta > std::numbers::pi / 2) theta -= std::numbers::pi;
    r.theta = theta;
    r.length = l.fit.length;
    r.vx = l.geom.mvx * 1000.0;
    r.vy = l.geom.mvy * 1000.0;
    r.events = l.events.size();
    r.key = l.key;
    observer_->on_track(r);
  }
  observer_->on_check_done(now);
}

}  // namespace pltrack
