// The hooks through which the spec's tracker (TrackerCore: commit.cpp,
// ticks.cpp, line_checks.cpp) calls the extensions of docs/algorithm.md
// ("Presets"). Each rule lives in its own file of this folder with its
// parameters, its state and its tests; this class only holds them and
// says, at each point of the spec's tick, which of them act. With every
// extension off (preset paper: Params{}), every hook leaves the spec's
// behaviour as it is, and the per-event hooks cost one test of a flag.
//
// The hooks, in the order of the data's path:
//   commit       on_unmatched_event, on_line_event, birth_join
//   refresh      adjust_fit (a refit line), adjust_idle (the others),
//                hibernation_density
//   check        begin_check; per line (may run in parallel: const):
//                vetoes_activation, retries_initialization, bridges_crossings,
//                bridged_run, ends_hibernation; then on_line_deleted;
//                merge_evidence (per line), keeps_apart; inherited_id,
//                end_check
//   track rows   reported_midpoint
#pragma once

#include <cstdint>
#include <vector>

#include "tracker/extensions/birth_join.hpp"
#include "tracker/extensions/centre_correction.hpp"
#include "tracker/extensions/clutter_flank.hpp"
#include "tracker/extensions/crossings.hpp"
#include "tracker/extensions/flanks.hpp"
#include "tracker/extensions/id_handover.hpp"
#include "tracker/extensions/init_retry.hpp"
#include "tracker/extensions/merge_evidence.hpp"
#include "tracker/extensions/motion_model.hpp"
#include "tracker/extensions/occupancy.hpp"
#include "tracker/extensions/scene_hibernation.hpp"
#include "tracker/extensions/scene_motion.hpp"
#include "tracker/extensions/stall.hpp"
#include "tracker/extensions/texture_under.hpp"
#include "tracker/line_merge.hpp"
#include "tracker/line_scratch.hpp"
#include "tracker/params.hpp"

namespace pltrack {

class Extensions {
 public:
  Extensions(SensorSize sensor, const Params& params, const MergeRule& merge);

  // --- commit (spec §4-§6, §9) ---
  // A filtered event that matched no line; `epoch`: the core's snapshot
  // epoch (TrackerCore::snapshot_epoch), which every tick changes.
  void on_unmatched_event(const Event& e, std::vector<Line>& lines, std::uint64_t epoch) {
    if (flanks_.on) flank_counter_.note(flanks_, e, lines, epoch);
  }
  // An event joined `l`.
  void on_line_event(Line& l) const {
    if (flanks_.on) l.ext.flanks.own += 1;
  }
  // A promotion the spec's merge test gave to no line: the line it joins instead, or null.
  Line* birth_join(const Line& fresh, const LineShape& b, std::vector<Line>& lines, Micros t) const {
    return birth_join_target(fresh, b, lines, t, merge_, p_);
  }

  // --- geometry refresh (spec §7) ---
  // After a plane fit at tick `now`.
  void adjust_fit(Line& l, Micros now) const {
    if (stall_.on()) {
      // A hibernated line whose events are dense enough to tell stands where
      // its newest events are (the spec: at the centroid of its events, which
      // lags behind its edge; a sparse line keeps that).
      if (l.state == LineState::Hibernated) {
        if (dense_enough(l.events, stall_)) l.fit = stand_at_newest(l.fit, l.events, now, stall_);
        return;
      }
      if (stands_still(l, now)) return;
    }
    if (motion_.on() && l.state != LineState::Hibernated) {
      l.fit = predict_motion(l.fit, l.events, now + p_.refit_interval_us / 2, motion_);
    }
  }
  // A line without new events since the last refresh (its fit stays).
  void adjust_idle(Line& l, Micros now) const {
    if (stall_.on()) stands_still(l, now);
  }
  // The hibernation switch's density threshold for `l` at `now`.
  double hibernation_density(const Line& l, Micros now) const { return pltrack::hibernation_density(l, now, p_, scene_); }

  // --- periodic checks (spec §8) ---
  // First thing at a check tick.
  void begin_check(Micros now, std::vector<Line>& lines) {
    if (scene_on_) scene_.estimate(now, lines);
  }
  // An INITIALIZING line whose connected run `run` is long enough stays
  // from ACTIVE (it is deleted, or retries).
  bool vetoes_activation(const Line& l, const BinRun& run, LineScratch& s) const {
    return lies_in_texture(l, p_.clutter_max_flank) || !run_occupied(run, p_.init_min_occupancy, s);
  }
  // An INITIALIZING line that failed its tests is kept for another try.
  bool retries_initialization(const Line& l, Micros now) const { return pltrack::retries_initialization(l, now, p_); }
  // Whether the trim of ACTIVE lines bridges crossings (then through bridged_run).
  bool bridges_crossings() const { return crossings_.on; }
  BinRun bridged_run(const Line& l, const Point2& m, Micros now, int max_empty, LineScratch& s,
                     const std::vector<Line>& lines) const {
    return pltrack::bridged_run(crossings_, l, m, now, max_empty, s, lines);
  }
  // A HIBERNATED line is deleted beyond the spec's rules.
  bool ends_hibernation(const Line& l, Micros now) const { return texture_under(l, now, p_, scene_); }
  // The merge step (§8.3): whether it reads the lines' evidence, a line's
  // evidence (per line, may run in parallel), and whether a pair that passed
  // the spec's test stays apart.
  bool checks_merge_evidence() const { return merge_evidence_.on(); }
  MergeEvidence merge_evidence(const Line& l, Micros now) const { return pltrack::merge_evidence(l, now, merge_evidence_); }
  bool keeps_apart(const LineShape& a, const MergeEvidence& ea, const MergeEvidence& eb) const {
    return evidence_apart(a, ea, eb, merge_evidence_);
  }
  // A line with an ID was deleted at a check (not as degenerate).
  void on_line_deleted(const Line& l, Micros now) { handover_.remember(l, now, p_); }
  // The IDs of a check tick: whether new ACTIVE lines may inherit one, and which.
  bool hands_over_ids() const { return handover_.on(); }
  void begin_ids(Micros now) { handover_.expire(now, p_); }
  std::int64_t inherited_id(const Line& fresh, const std::vector<Line>& lines, Micros now, std::vector<bool>& taken) {
    return handover_.take(fresh, lines, now, taken, scene_, p_);
  }
  // After the check's refresh, before its track rows.
  void end_check(Micros now, std::vector<Line>& lines) const;

  // --- track rows (spec §10) ---
  Point2 reported_midpoint(const Line& l, const Point2& m) const { return pltrack::reported_midpoint(l, m); }

 private:
  // An ACTIVE line whose edge stopped stands at its newest events (stall.hpp); whether it did.
  bool stands_still(Line& l, Micros now) const {
    if (l.state != LineState::Active || !stalled(l.fit, l.events, now, stall_)) return false;
    l.fit = stand_at_newest(l.fit, l.events, now, stall_);
    return true;
  }

  Params p_;
  MergeRule merge_;
  FlankRule flanks_;
  FlankCounter flank_counter_;
  CentreRule centre_;
  CrossingRule crossings_;
  MotionModel motion_;
  StallRule stall_;
  MergeEvidenceRule merge_evidence_;
  bool scene_on_ = false;  // some rule reads the scene's motion
  SceneMotion scene_;
  IdHandover handover_;
};

}  // namespace pltrack
