// The time grid (spec §2) and what runs on it: geometry refresh with the
// hibernation switch (§7) at every refit tick, periodic checks (§8) at every
// check tick. Only here do existing objects change their geometry.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "tracker/line_merge.hpp"
#include "tracker/runs.hpp"
#include "tracker/tracker_core.hpp"

namespace pltrack {
namespace {

Micros floor_div(Micros a, Micros b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0)) ? 1 : 0); }

// each_line's work of a plane fit, in events visited (ParallelLoop::min_work).
constexpr std::uint64_t kFitWork = 512;
// ... and of a cluster's line fit (2-D, from its moments: about a quarter).
constexpr std::uint64_t kClusterFitWork = 128;

std::uint64_t events_of(const std::vector<Line>& lines) {
  std::uint64_t n = 0;
  for (const Line& l : lines) n += l.events.size();
  return n;
}

// The sparser of a line's two flank counts (Line::flank_n), and whether it
// exceeds `per_own` events per event of the line's own (at least one): the
// flank rules' common test (clutter_max_flank, init_retry_max_flank,
// hibernated_max_flank).
double sparser_flank(const Line& l) { return std::min(l.flank_n[0], l.flank_n[1]); }
bool sparser_flank_above(const Line& l, double per_own) { return sparser_flank(l) > per_own * std::max(l.own_n, 1.0); }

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
      // Extension: the fit moved to where the motion model puts the line in
      // the middle of the next refit interval (a hibernated line stands still).
      if (motion_.on() && l.state != LineState::Hibernated) {
        l.fit = predict_motion(l.fit, l.events, now + params_.refit_interval_us / 2, motion_);
      }
    }
    l.dirty = false;
    if (params_.hibernation && l.state != LineState::Initializing) {
      const double recent = static_cast<double>(l.events.count_after(recent_after));
      // Extension (hibernation_scene_density): where the scene hardly moves
      // the line across itself, few events are what to expect.
      const bool scene_slow = params_.hibernation_scene_density > 0 && scene_slow_across(l, now);
      const double density = scene_slow ? params_.hibernation_scene_density : params_.hibernation_density;
      const bool sparse = recent < density * l.fit.length;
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

// Extension (hibernated_max_flank): the flank events of the check interval
// that ends now lie on both sides of the still line, as many as its own.
bool TrackerCore::texture_under(const Line& l, Micros now) const {
  if (!(params_.hibernated_max_flank > 0) || scene_slow_across(l, now)) return false;
  return sparser_flank(l) >= params_.hibernated_min_flank && sparser_flank_above(l, params_.hibernated_max_flank);
}

bool TrackerCore::scene_slow_across(const Line& l, Micros now) const {
  if (scene_motion_.empty() || !l.geom.matchable) return false;
  const SceneMotion& sm = scene_motion_.back();
  if (!sm.known || now - sm.t > params_.check_interval_us) return false;
  const double cx = (sensor_.width - 1) / 2.0, cy = (sensor_.height - 1) / 2.0;
  const Point2 m = line_midpoint(l.geom, now);
  const double across = l.geom.ux * (sm.vx - sm.w * (m.y - cy)) + l.geom.uy * (sm.vy + sm.w * (m.x - cx));  // px/ms
  return std::fabs(across) * 1000.0 < params_.hibernation_scene_speed_px_s;
}

void TrackerCore::compact_clusters() {
  std::erase_if(clusters_, [](const Cluster& c) { return !c.alive; });
}

void TrackerCore::check(Micros now) {
  if ((params_.id_handover && params_.handover_scene_motion) || params_.hibernation_scene_density > 0) {
    estimate_scene_motion(now);
  }
  check_clusters(now);
  check_lines(now);
  merge_lines(now);
  assign_ids(now);
  refresh(now);
  if (flanks_) update_flanks(now);
  emit_tracks(now);
}

// Extension centre_correction: a line whose flank events of the last check
// interval lie on one side only, as many as centre_min_ratio of its own
// events there, holds one edge of a wide line; the other edge is the mean
// offset of those events, and the line's reported midpoint moves halfway to
// it (smoothed over checks: half the old shift, half the new). With enough
// events of its own and no such side, the shift decays by half.
// Lines without an ID (INITIALIZING) keep counting until their activation
// (clutter_max_flank reads their counts there).
void TrackerCore::update_flanks(Micros now) {
  constexpr double kMinFlank = 10;        // events on the busier side, at least
  constexpr double kMaxOtherSide = 0.25;  // the other side holds at most this share of them
  constexpr double kMinOwn = 20;          // events of its own that make a missing side evidence
  const Micros since = now - params_.check_interval_us;
  for (Line& l : lines_) {
    if (l.id < 0) continue;
    if (params_.centre_correction) {
      const double own = static_cast<double>(l.events.count_after(since));
      const int hi = l.flank_n[1] > l.flank_n[0] ? 1 : 0;
      const double n_hi = l.flank_n[hi], n_lo = l.flank_n[1 - hi];
      if (n_hi >= kMinFlank && n_hi >= params_.centre_min_ratio * own && n_lo <= kMaxOtherSide * n_hi) {
        l.centre_shift = 0.5 * l.centre_shift + 0.5 * (0.5 * l.flank_sum[hi] / n_hi);
      } else if (own >= kMinOwn) {
        l.centre_shift *= 0.5;
      }
    }
    l.flank_n[0] = l.flank_n[1] = 0;
    l.flank_sum[0] = l.flank_sum[1] = 0;
    l.own_n = 0;
  }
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

// Projects the line's events on its direction through m(now), into their
// bins (s.bins), and returns the longest run of bins.
BinRun TrackerCore::connected_run(const Line& l, Micros now, int max_empty, LineScratch& s, bool bridge) const {
  const Point2 m = line_midpoint(l.geom, now);
  const std::size_t n = l.events.size();
  s.bins.resize(n);
  s.along.resize(n);
  std::int64_t* out = s.bins.data();
  double* along = s.along.data();
  const double bin = params_.bin_px, dx = l.fit.dx, dy = l.fit.dy;
  // The smallest and largest bin on the way (longest_run_of_bins needs them).
  std::int64_t lo = std::numeric_limits<std::int64_t>::max(), hi = std::numeric_limits<std::int64_t>::min();
  const auto put = [&](double p, std::int64_t b) {
    *along++ = p;
    *out++ = b;
    lo = std::min(lo, b);
    hi = std::max(hi, b);
  };
  int exponent = 0;
  if (std::frexp(bin, &exponent) == 0.5) {
    // A power of two (the default 2 px): s / bin == s * (1 / bin) exactly
    // (1 / bin is exact, and both round the same real number once), and the
    // multiplication saves the division per event of every check.
    const double inv = 1.0 / bin;
    for (const PointEvent& e : l.events) {
      const double p = dx * (e.x - m.x) + dy * (e.y - m.y);
      put(p, floor_to_int(p * inv));
    }
  } else {
    for (const PointEvent& e : l.events) {
      const double p = dx * (e.x - m.x) + dy * (e.y - m.y);
      put(p, bin_of(p, bin));
    }
  }
  s.own_bins = n;
  if (!bridge) return n == 0 ? BinRun{} : longest_run_of_bins(s.bins, lo, hi, max_empty, s.runs);
  return bridged_run(l, m, now, max_empty, s);
}

// Extension (bridge_crossings): where another line crosses this one, the
// events there match both lines and are dropped (§4), which leaves a gap
// that would cut the line in two at the trim of an ACTIVE line. The bins
// where a crossing line with an ID takes events count as filled, between
// the line's own first and last bin; the run found is then shrunk to the
// bins that hold the line's own events. Reads only what the per-line check
// pass does not write (the other lines' id, fit and geometry), so it may
// run in parallel with the other lines' checks.
BinRun TrackerCore::bridged_run(const Line& l, const Point2& m, Micros now, int max_empty, LineScratch& s) const {
  std::vector<std::int64_t>& bins = s.bins;
  const std::size_t own = bins.size();
  if (own == 0) return longest_run_of_bins(bins, max_empty, s.runs);
  std::int64_t lo = bins[0], hi = bins[0];
  for (const std::int64_t b : bins) {
    lo = std::min(lo, b);
    hi = std::max(hi, b);
  }
  for (const Line& o : lines_) {
    if (&o == &l || o.id < 0 || !o.geom.matchable || o.fit.degenerate) continue;  // established lines only
    const double c = l.fit.dx * o.fit.dx + l.fit.dy * o.fit.dy;
    if (!((c < 0 ? -c : c) < merge_rule_.cos_angle)) continue;  // nearly parallel: merging's business
    // Where o's line crosses this one, along this one from m.
    const Point2 mo = line_midpoint(o.geom, now);
    const double ud = o.geom.ux * l.fit.dx + o.geom.uy * l.fit.dy;  // sin of the angle between them
    const double at = (o.geom.ux * (mo.x - m.x) + o.geom.uy * (mo.y - m.y)) / ud;
    const double rx = m.x + at * l.fit.dx - mo.x, ry = m.y + at * l.fit.dy - mo.y;
    if (!(rx * rx + ry * ry < o.geom.reach * o.geom.reach)) continue;  // beyond o's reach: it takes no events there
    const double half = params_.line_add_distance_px / (ud < 0 ? -ud : ud) + params_.bin_px;
    const std::int64_t b0 = std::max(lo, bin_of(at - half, params_.bin_px));
    const std::int64_t b1 = std::min(hi, bin_of(at + half, params_.bin_px));
    for (std::int64_t b = b0; b <= b1; ++b) bins.push_back(b);
  }
  BinRun run = longest_run_of_bins(bins, max_empty, s.runs);
  std::int64_t first = run.last + 1, last = run.first - 1;
  for (std::size_t i = 0; i < own; ++i) {
    const std::int64_t b = bins[i];
    if (b < run.first || b > run.last) continue;
    first = std::min(first, b);
    last = std::max(last, b);
  }
  if (first > last) return BinRun{};
  return BinRun{first, last};
}

// Extension (init_min_occupancy): whether enough of the run's bins hold
// events, reading the bins of the connected_run call that found it.
bool TrackerCore::run_occupied(const BinRun& run, LineScratch& s) const {
  if (!(params_.init_min_occupancy > 0) || run.bins() <= 0) return true;
  s.occupied.assign(static_cast<std::size_t>(run.bins()), false);
  std::int64_t filled = 0;
  for (std::size_t i = 0; i < s.own_bins; ++i) {  // the line's own events: a bridged crossing is not support
    const std::int64_t b = s.bins[i];
    if (b < run.first || b > run.last) continue;
    const auto k = static_cast<std::size_t>(b - run.first);
    if (!s.occupied[k]) ++filled;
    s.occupied[k] = true;
  }
  return static_cast<double>(filled) >= params_.init_min_occupancy * static_cast<double>(run.bins());
}

// Keeps only the events inside `run`, reading the bins of the
// connected_run call that found it (so the events are projected once), and
// notes the extent of the events kept from the same projections: the merge
// step's measure_extent, with the same comparisons in the same order.
void TrackerCore::keep_run(Line& l, const BinRun& run, const LineScratch& s, KnownExtent& extent) {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  const auto extend = [&](double p) {
    if (p < lo) lo = p;
    if (p > hi) hi = p;
  };
  if (run.bins() <= 0) {  // keeps every event
    for (std::size_t i = 0; i < l.events.size(); ++i) extend(s.along[i]);
  } else {
    const std::size_t removed = l.events.keep_if([&](std::size_t i, const PointEvent&) {
      const std::int64_t b = s.bins[i];
      const bool keep = b >= run.first && b <= run.last;
      if (keep) extend(s.along[i]);
      return keep;
    });
    if (removed > 0) l.dirty = true;
  }
  extent = {true, lo, hi};
}

// One line's part of the check: its cleanup, connected length or trimming
// and the removal rules, reading and writing only this line.
TrackerCore::LineCheck TrackerCore::check_line(Line& l, Micros now, LineScratch& s, KnownExtent& extent) const {
  extent = KnownExtent{};
  if (l.fit.degenerate) return LineCheck::RemoveDegenerate;  // degenerate lines go first, nothing else is asked of them
  if (l.state != LineState::Hibernated) {
    if (l.events.drop_before(now - params_.line_cleanup_age_us) > 0) l.dirty = true;
  }
  bool remove = false;
  bool became_active = false;
  if (l.state == LineState::Initializing && now - l.promotion_t >= params_.init_period_us) {
    const BinRun run = connected_run(l, now, params_.init_max_empty_bins, s);
    // Extension (clutter_max_flank): flank events on both sides of it, over
    // its initialization, as many as its own: it lies in texture.
    const bool clear = !(params_.clutter_max_flank > 0) || !sparser_flank_above(l, params_.clutter_max_flank);
    if (static_cast<double>(run.bins()) * params_.bin_px >= params_.init_min_length_px && clear && run_occupied(run, s)) {
      keep_run(l, run, s, extent);
      l.state = LineState::Active;
      became_active = true;
    } else if (params_.init_retry_us > 0 && now - l.promotion_t < params_.init_period_us + params_.init_retry_us &&
               !sparser_flank_above(l, params_.init_retry_max_flank)) {
      // Extension (init_retry_us): it failed a test, but almost nothing
      // lies beside it on its sparser side (no texture): it stays
      // INITIALIZING and is tested again at the next checks.
    } else {
      remove = true;
    }
  }
  if (!remove && l.state == LineState::Active && !became_active) {
    keep_run(l, connected_run(l, now, trim_max_empty_, s, params_.bridge_crossings), s, extent);
    remove = now - l.last_event_t > params_.line_deletion_age_us || l.fit.length < params_.line_min_length_px;
  }
  if (!remove && l.state == LineState::Hibernated) {
    remove = now - l.hibernation_start > params_.max_hibernation_us || texture_under(l, now);
  }
  if (!remove) {
    const Point2 m = line_midpoint(l.geom, now);
    remove = !(m.x >= 0 && m.y >= 0 && m.x < sensor_.width && m.y < sensor_.height);
  }
  return remove ? LineCheck::Remove : LineCheck::Keep;
}

void TrackerCore::check_lines(Micros now) {
  // Each line's part on its own (through the loop: in parallel), then, in
  // index order, what reaches beyond one line.
  std::vector<LineCheck> verdicts(lines_.size(), LineCheck::Keep);
  extents_.assign(lines_.size(), KnownExtent{});
  each_line(events_of(lines_),
            [&](LineScratch& s, std::size_t i) { verdicts[i] = check_line(lines_[i], now, s, extents_[i]); });
  std::vector<bool> removed(lines_.size(), false);
  std::size_t w = 0;
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    removed[i] = verdicts[i] != LineCheck::Keep;
    if (verdicts[i] == LineCheck::Remove && params_.id_handover && lines_[i].id >= 0) remember_lost(lines_[i], now);
    if (!removed[i]) extents_[w++] = extents_[i];  // the extents follow their lines
  }
  extents_.resize(w);
  remove_lines(removed);
}

void TrackerCore::merge_lines(Micros now) {
  // Geometry is frozen for the whole step: shapes (with the extents of the
  // events) are computed once. Because
  // a survivor keeps A's shape and a pair's test reads only shapes, a pair
  // that did not merge never merges later in the step, so one ordered pass
  // over the pairs equals "apply the first merging pair, search again from
  // the start".
  // The extents check_lines just found (lines unchanged since: no refit in
  // between) are taken as they are; only the other lines are projected.
  std::vector<LineShape> shapes(lines_.size());
  const bool have_extents = extents_.size() == lines_.size();
  std::uint64_t work = 0;
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    if (!have_extents || !extents_[i].known) work += lines_[i].events.size();
  }
  each_line(work, [&](LineScratch&, std::size_t i) {
    shapes[i] = line_shape(lines_[i], now);
    if (have_extents && extents_[i].known) {
      shapes[i].lo = extents_[i].lo;
      shapes[i].hi = extents_[i].hi;
    } else {
      measure_extent(shapes[i], lines_[i].events);
    }
  });
  extents_.clear();
  std::vector<bool> gone(lines_.size(), false);
  bool any = false;
  for (std::size_t a = 0; a < lines_.size(); ++a) {
    if (gone[a]) continue;
    for (std::size_t b = a + 1; b < lines_.size(); ++b) {
      if (gone[b] || !lines_should_merge(shapes[a], shapes[b], merge_rule_)) continue;
      Line& A = lines_[a];
      Line& B = lines_[b];
      A.events.merge_from(B.events);
      A.dirty = true;
      if (B.id >= 0 && (A.id < 0 || B.id < A.id)) A.id = B.id;  // no ID counts as higher than any ID
      const LineState merged = std::max(A.state, B.state);
      if (merged == LineState::Initializing) A.promotion_t = std::min(A.promotion_t, B.promotion_t);
      if (merged == LineState::Hibernated) {
        if (A.state == LineState::Hibernated && B.state == LineState::Hibernated) {
          A.hibernation_start = std::min(A.hibernation_start, B.hibernation_start);
        } else if (B.state == LineState::Hibernated) {
          A.hibernation_start = B.hibernation_start;
        }
      }
      A.state = merged;
      A.last_event_t = std::max(A.last_event_t, B.last_event_t);
      gone[b] = true;
      any = true;
    }
  }
  if (any) remove_lines(gone);
}

void TrackerCore::remove_lines(const std::vector<bool>& remove) {
  std::size_t w = 0;
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    if (remove[i]) continue;
    if (w != i) lines_[w] = std::move(lines_[i]);
    ++w;
  }
  lines_.resize(w);
}

void TrackerCore::assign_ids(Micros now) {
  if (!params_.id_handover) {
    for (Line& l : lines_) {
      if (l.state == LineState::Active && l.id < 0) {
        l.id = next_id_++;
        ++counts_.ids_given;
      }
    }
    return;
  }
  const Micros max_age = params_.handover_scene_motion ? std::max(params_.handover_age_us, params_.handover_scene_age_us)
                                                      : params_.handover_age_us;
  std::erase_if(lost_, [&](const LostLine& d) { return now - d.lost_t > max_age; });
  std::vector<bool> taken(lines_.size(), false);  // live donors whose ID moved on: removed below
  bool any_taken = false;
  for (Line& l : lines_) {
    if (l.state != LineState::Active || l.id >= 0) continue;
    l.id = take_handover_id(l, now, taken);
    if (l.id >= 0) {
      any_taken = true;
      continue;
    }
    l.id = next_id_++;
    ++counts_.ids_given;
  }
  if (any_taken) remove_lines(taken);  // their IDs live on in the new lines
}

// Extension (handover_scene_motion): the image motion common to the tracked
// lines over the check interval that ends now, as a velocity (vx, vy) and a
// roll rate w about the image centre: each ACTIVE line with an ID and an
// event within the interval gives one equation, its speed across itself =
// u . (v + w J (m - c)) (u its normal, m its midpoint, J the quarter turn),
// solved by least squares with a small pull towards no motion (motion along
// parallel lines is not observable; it stays near zero). Fewer than three
// such lines: unknown (a lost line is not carried across that time).
void TrackerCore::estimate_scene_motion(Micros now) {
  constexpr double kRollScale = 100;  // px: w is solved as w * kRollScale, in px/ms like v
  constexpr double kRidge = 0.5;      // in lines' weight: the pull towards no motion
  const double cx = (sensor_.width - 1) / 2.0, cy = (sensor_.height - 1) / 2.0;
  constexpr Micros kSnapWindowUs = 160000;
  double m[3][3] = {}, r[3] = {};
  int n = 0;
  for (Line& l : lines_) {
    if (l.id < 0 || l.state != LineState::Active || !l.geom.matchable || l.fit.degenerate) continue;
    if (now - l.last_event_t > params_.check_interval_us || l.fit.length < params_.line_min_length_px) continue;
    const Point2 p = line_midpoint(l.geom, now);
    // The line's longest fit of the last one to two windows.
    if (!l.snap_cur.valid) {
      l.snap_window_start = now;
    } else if (now - l.snap_window_start >= kSnapWindowUs) {
      l.snap_prev = l.snap_cur;
      l.snap_cur = Line::Snap{};
      l.snap_window_start = now;
    }
    if (!l.snap_cur.valid || l.fit.length >= l.snap_cur.length) l.snap_cur = {p.x, p.y, l.fit.dx, l.fit.dy, l.fit.length, now, true};
    const double a[3] = {l.geom.ux, l.geom.uy, (l.geom.ux * -(p.y - cy) + l.geom.uy * (p.x - cx)) / kRollScale};
    const double b = l.geom.ux * l.geom.mvx + l.geom.uy * l.geom.mvy;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m[i][j] += a[i] * a[j];
      r[i] += a[i] * b;
    }
    ++n;
  }
  SceneMotion sm;
  sm.t = now;
  if (n >= 3) {
    for (int i = 0; i < 3; ++i) m[i][i] += kRidge;
    // Gaussian elimination (the matrix is symmetric positive definite).
    for (int k = 0; k < 3; ++k) {
      for (int i = k + 1; i < 3; ++i) {
        const double f = m[i][k] / m[k][k];
        for (int j = k; j < 3; ++j) m[i][j] -= f * m[k][j];
        r[i] -= f * r[k];
      }
    }
    double x[3];
    for (int i = 2; i >= 0; --i) {
      double v = r[i];
      for (int j = i + 1; j < 3; ++j) v -= m[i][j] * x[j];
      x[i] = v / m[i][i];
    }
    sm.vx = x[0];
    sm.vy = x[1];
    sm.w = x[2] / kRollScale;
    sm.known = true;
  }
  scene_motion_.push_back(sm);
  // Kept as far back as a lost line's last fit may lie: a hibernated line
  // deleted after max_hibernation_us, then available for handover_scene_age_us.
  const Micros keep_after = now - params_.handover_scene_age_us - params_.max_hibernation_us -
                           params_.line_deletion_age_us - params_.check_interval_us;
  std::size_t drop = 0;
  while (drop < scene_motion_.size() && scene_motion_[drop].t < keep_after) ++drop;
  if (drop > 0) scene_motion_.erase(scene_motion_.begin(), scene_motion_.begin() + static_cast<std::ptrdiff_t>(drop));
}

bool TrackerCore::carry_lost(const LostLine& d, Micros now, Point2& at, double& dx, double& dy) const {
  const double cx = (sensor_.width - 1) / 2.0, cy = (sensor_.height - 1) / 2.0;
  if (!d.snap.valid) return false;
  at = {d.snap.x, d.snap.y};
  dx = d.snap.dx;
  dy = d.snap.dy;
  Micros t = d.snap.t;
  Micros prev = 0;
  bool first = true;
  for (const SceneMotion& sm : scene_motion_) {
    const Micros from = first ? sm.t - params_.check_interval_us : prev;
    if (first && from > t) return false;  // the history does not reach back to the last event
    first = false;
    prev = sm.t;
    const Micros a = std::max(t, from), b = std::min(sm.t, now);
    if (b <= a) continue;
    if (!sm.known) return false;
    const double dt = static_cast<double>(b - a) / 1000.0;
    // A rotation by w dt written with + - * / only (the Cayley form: angle
    // 2 atan(w dt / 2), within (w dt)^3 / 12 of it), so every platform
    // rounds it alike.
    const double h = sm.w * dt / 2, q = 1 + h * h;
    const double c = (1 - h * h) / q, s = 2 * h / q;
    const double rx = at.x - cx, ry = at.y - cy;
    at.x = cx + c * rx - s * ry + sm.vx * dt;
    at.y = cy + s * rx + c * ry + sm.vy * dt;
    const double ndx = c * dx - s * dy, ndy = s * dx + c * dy;
    dx = ndx;
    dy = ndy;
    t = b;
  }
  return t == now;
}

void TrackerCore::remember_lost(const Line& l, Micros now) {
  if (l.fit.degenerate) return;
  // Where the line was at its last event, moving as its fit says (also for a
  // hibernated line, whose match geometry stands still at the centroid).
  const LineGeom moving = make_line_geom(l.fit, LineState::Active, l.events.origin(), params_);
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
  const bool prev_longer = l.snap_prev.valid && (!l.snap_cur.valid || l.snap_prev.length > l.snap_cur.length);
  d.snap = prev_longer ? l.snap_prev : l.snap_cur;
  lost_.push_back(d);
}

// The ID a line that has just become ACTIVE continues, or -1. Candidates:
// lines deleted within handover_age_us, and live lines with an ID that had
// no event for handover_stale_us (after a reversal the old line overshoots
// the edge and starves while the new one forms on the edge). A candidate
// matches when the directions are within the angle and the new line's
// midpoint, predicted back to the candidate's last event, lies within the
// distance of the candidate's line there and on its extent; the nearest
// wins (ties: the lower ID). A live candidate whose ID moves on is deleted.
std::int64_t TrackerCore::take_handover_id(const Line& fresh, Micros now, std::vector<bool>& taken) {
  if (fresh.fit.degenerate) return -1;
  // Distances are compared in units of their gate (the scene-carried
  // position has a gate of its own); ties go to the lower ID.
  double best = 1.0;
  std::int64_t best_id = -1;
  std::ptrdiff_t best_live = -1, best_lost = -1;
  const auto consider = [&](std::int64_t id, const Point2& at, double dx, double dy, double ux, double uy, double length,
                            Micros t_ref, double gate) {
    if (!directions_within(fresh.fit.dx, fresh.fit.dy, dx, dy, cos_handover_)) return false;
    const Point2 m = line_midpoint(fresh.geom, t_ref);
    const double across = std::fabs(ux * (m.x - at.x) + uy * (m.y - at.y)) / gate;
    const double along = std::fabs(dx * (m.x - at.x) + dy * (m.y - at.y));
    if (along > (length + fresh.fit.length) / 2 + params_.line_reach_px) return false;
    if (across < best || (across == best && best_id >= 0 && id < best_id)) {
      best = across;
      best_id = id;
      return true;
    }
    return false;
  };
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    const Line& d = lines_[i];
    if (&d == &fresh || taken[i] || d.id < 0 || d.fit.degenerate) continue;
    if (now - d.last_event_t < params_.handover_stale_us) continue;
    const LineGeom moving = make_line_geom(d.fit, LineState::Active, d.events.origin(), params_);
    if (consider(d.id, line_midpoint(moving, d.last_event_t), d.fit.dx, d.fit.dy, moving.ux, moving.uy, d.fit.length,
                 d.last_event_t, params_.handover_distance_px)) {
      best_live = static_cast<std::ptrdiff_t>(i);
      best_lost = -1;
    }
  }
  for (std::size_t k = 0; k < lost_.size(); ++k) {
    const LostLine& d = lost_[k];
    bool better = now - d.lost_t <= params_.handover_age_us &&
                  consider(d.id, d.at, d.dx, d.dy, d.ux, d.uy, d.length, d.last_event_t, params_.handover_distance_px);
    if (params_.handover_scene_motion && now - d.lost_t <= params_.handover_scene_age_us) {
      // Also where the scene's motion has carried it by now.
      Point2 at;
      double dx = 0, dy = 0;
      if (carry_lost(d, now, at, dx, dy) && consider(d.id, at, dx, dy, -dy, dx, d.snap.length, now, params_.handover_scene_distance_px)) {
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

void TrackerCore::emit_tracks(Micros now) {
  if (!observer_) return;
  for (const Line& l : lines_) {
    if (l.id < 0 && !(params_.output_initializing && l.state == LineState::Initializing)) continue;
    TrackRow r;
    r.t = now;
    r.id = l.id;
    r.state = l.state;
    Point2 m = line_midpoint(l.geom, now);
    if (l.centre_shift != 0) {  // centre_correction: along the canonical normal
      const double sign = (l.geom.uy < 0 || (l.geom.uy == 0 && l.geom.ux < 0)) ? -1.0 : 1.0;
      m.x += l.centre_shift * sign * l.geom.ux;
      m.y += l.centre_shift * sign * l.geom.uy;
    }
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
}

}  // namespace pltrack
