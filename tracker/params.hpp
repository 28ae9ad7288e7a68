// Every tunable number of the tracker, with the defaults of the spec (§11).
// Times are integer microseconds (exact comparisons), lengths in pixels.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/events.hpp"

namespace pltrack {

struct Params {
  // §3 filter
  Micros refractory_same_us = 8000;
  Micros refractory_opposite_us = 1000;
  int neighbourhood_size = 5;  // odd window side, px
  Micros neighbourhood_max_age_us = 70000;
  int neighbourhood_min_count = 3;
  // §6 chain growth
  Micros chain_max_age_us = 50000;
  int chain_max_events = 10;
  int chain_min_events = 7;
  double chain_fit_tolerance_px = 1.0;
  // §5 clusters
  double cluster_add_distance_px = 1.3;
  double cluster_midpoint_factor = 1.0;
  double cluster_merge_angle_deg = 15.0;
  Micros cluster_cleanup_age_us = 50000;
  Micros cluster_deletion_age_us = 40000;
  int cluster_min_events = 7;
  // §9 promotion
  double promotion_eigenvalue = 1.2;
  int promotion_min_events = 35;  // promotion needs strictly more events
  double promotion_min_length_px = 30.0;
  // §4 lines
  double line_add_distance_px = 1.8;
  double line_reach_px = 10.0;
  // §8 initialization
  Micros init_period_us = 90000;
  double init_min_length_px = 70.0;
  double bin_px = 2.0;
  int init_max_empty_bins = 1;  // "never two consecutive empty bins"
  // §8 merging
  double line_merge_angle_deg = 8.0;
  double line_merge_distance_px = 3.5;
  double line_merge_gap_px = 10.0;  // project decision: collinear pieces whose events are this close merge (spec: overlap only)
  // §7 / §8 hibernation
  bool hibernation = true;
  double hibernation_density = 0.08;  // events per px
  Micros hibernation_window_us = 25000;
  Micros max_hibernation_us = 1000000;
  // §8 line maintenance
  Micros line_cleanup_age_us = 50000;
  Micros line_deletion_age_us = 200000;
  double line_min_length_px = 30.0;
  double trim_gap_px = 10.0;
  // §7 degenerate fit threshold on n_x^2 + n_y^2
  double degenerate_normal_xy = 1e-6;
  // §2 time grid
  Micros refit_interval_us = 5000;
  Micros check_interval_us = 20000;
  bool flush_final_check = false;
  // §10 output
  bool output_initializing = false;

  // Extensions beyond the spec (docs/algorithm.md, "Presets"; each rule in
  // its own file of tracker/extensions/, which names the parameters it
  // reads). The values here are the spec's behaviour (preset `paper`);
  // preset `robust` turns them on. Each is host-side (commit / ticks), so
  // the backends' verdicts and kernels are untouched.
  // ID hand-over: a line that becomes ACTIVE inherits the ID of a line lost
  // recently (deleted, or stale: without events) that it continues:
  // directions within the angle, and its position, predicted back to the
  // lost line's last event, within the distance of that line.
  bool id_handover = false;
  double handover_angle_deg = 5.0;
  double handover_distance_px = 8.0;
  Micros handover_age_us = 1000000;   // a deleted line's ID stays available this long
  Micros handover_stale_us = 30000;   // a live line is a donor once without events this long
  // ... and a deleted line is also carried forward from its last event by
  // the scene's common motion (a translation and a roll about the image
  // centre fitted at every check to the speeds of the tracked lines): the
  // new line matches when it lies within the gates of where the lost line
  // would be now. false: only the new line's own model, predicted back.
  bool handover_scene_motion = false;
  double handover_scene_distance_px = 8.0;  // ... the position gate there, px
  Micros handover_scene_age_us = 1000000;   // ... how long a deleted line's ID stays available that way
  // Duplicates at birth: a promotion that the merge test does not join to
  // a line still joins an aligned ACTIVE or HIBERNATED line whose band (this
  // far from its inferred line, overlapping it) it lies in. 0: off (spec).
  double birth_join_distance_px = 0.0;
  // ... and only when the two disagree on the speed across the line by at
  // least this (a reversal or a turn; a neighbour moving alike is a
  // separate line). 0: any.
  double birth_join_min_dv_px_s = 0.0;
  // Motion model (tracker/extensions/motion_model.hpp): after each plane fit of an ACTIVE or
  // INITIALIZING line, fit the angle's rate (rotation) and the acceleration
  // across the line to the events' offsets, and move the fit to its
  // prediction for the middle of the next refit interval. Off: the spec's
  // constant-velocity plane.
  bool motion_rotation = false;
  bool motion_acceleration = false;
  int motion_min_events = 20;           // the model needs this many events ...
  Micros motion_min_span_us = 10000;    // ... spanning this much time
  double motion_max_turn_deg = 10.0;    // a larger predicted turn keeps the plane fit
  double motion_max_shift_px = 20.0;    // a larger predicted shift from the plane keeps the plane fit
  double motion_min_t = 0.0;            // a term below this many standard errors is left out (0: kept)
  // ... and where the events of the last motion_reanchor_recent_us (at
  // least motion_reanchor_min_events) lie on average more than
  // motion_reanchor_px across from the plane's prediction (a sharp change of
  // speed, which a fit over 50 ms follows late), the line's speed and
  // position come from its events of the last motion_reanchor_fit_us alone.
  // 0: off.
  double motion_reanchor_px = 0.0;
  Micros motion_reanchor_recent_us = 2000;
  Micros motion_reanchor_fit_us = 5000;
  int motion_reanchor_min_events = 30;
  // Lines that stop (tracker/extensions/stall.hpp: the turn of a reversal;
  // an edge fires in proportion to its speed and not at all while it
  // stands): a moving line whose events of the last stall_us are fewer than
  // stall_share of what its rate over its events predicts (at least
  // stall_min_expected events), its newest stall_newest events not
  // stall_ahead_px ahead of the plane (a line falling behind), stands at the
  // offset of those newest events, speed 0; a hibernated line stands there
  // too (spec: at its centroid). 0: off.
  double stall_share = 0.0;
  Micros stall_us = 3000;
  double stall_min_expected = 30.0;
  int stall_newest = 20;
  double stall_ahead_px = 0.5;
  // Merges by evidence (tracker/extensions/merge_evidence.hpp: a wide
  // cable's two edge lines, whose predictions cross at a turn): two lines
  // with IDs that pass the merge test stay apart where the mean positions of
  // their newest line_merge_evidence_events events, brought to the check's
  // time at each line's speed, lie line_merge_evidence_px or more apart
  // across the first. 0: off.
  double line_merge_evidence_px = 0.0;
  int line_merge_evidence_events = 20;
  // Clutter rejection at initialization: an INITIALIZING line whose
  // connected run has fewer non-empty bins than this fraction of its bins
  // is deleted instead of becoming ACTIVE. A line's events cover its whole
  // length; texture that happens to line up is a chain of blobs. 0: off.
  double init_min_occupancy = 0.0;
  // Crossings: at the trim of an ACTIVE line (§8.2), the bins where another
  // line with an ID crosses it count as filled, so a crossing, whose events
  // both lines drop (§4), does not cut the line in two. false: spec.
  bool bridge_crossings = false;
  // Unmatched events beside a line: a filtered event that matches no line
  // and lies at most this far beyond a line's band (line_add_distance_px),
  // within its reach, is counted for that line, by side. Read by the rules
  // below (centre_correction, clutter_max_flank, init_retry_us,
  // hibernated_max_flank; when all are off nothing is counted).
  double flank_px = 5.0;
  // Wide lines: the line band holds one edge of a line wider than about
  // 2 px; the other edge's events match nothing and lie beside it. A line
  // with an ID whose flank events of a check interval lie on one side only
  // reports the middle between its events and theirs (the track rows' x, y;
  // tracking itself is unchanged). false: spec.
  bool centre_correction = false;
  // ... only when that side holds at least this many events per event the
  // line received in the check interval.
  double centre_min_ratio = 0.3;
  // Clutter: a line in textured ground has unmatched events on both sides,
  // a line against the sky (or a wide line, with its other edge on one
  // side) does not. An INITIALIZING line whose sparser side held more than
  // this many flank events per event it received during its initialization
  // is deleted instead of becoming ACTIVE. 0: off.
  double clutter_max_flank = 0.0;
  // Initialization retries: an INITIALIZING line that fails the tests at
  // the end of its period (§8.1; mostly a connected run short of
  // init_min_length_px: a slow segment fires too few events within the
  // 50 ms cleanup age, or a crossing cuts its run) but whose sparser flank
  // held at most init_retry_max_flank events per event of its own (no
  // texture beside it) stays INITIALIZING and is tested again at every
  // check, up to this long after its period, instead of being deleted.
  // 0: off (spec).
  Micros init_retry_us = 0;
  double init_retry_max_flank = 0.05;
  // Lines the scene stops: an event camera sees a line only while it moves
  // across itself. Where the scene's motion across a line slows (the turn
  // of a wandering camera, or a camera moving along the line), the line's
  // events fade, and the trim (§8.2) cuts them apart and deletes the line
  // before the spec's density says to hibernate. While the scene's common
  // motion (the estimate of handover_scene_motion, at the last check)
  // moves a line across itself slower than hibernation_scene_speed_px_s,
  // few events are what to expect: the line hibernates below
  // hibernation_scene_density events per px (within hibernation_window_us)
  // instead of hibernation_density, and wakes above it. 0: off (spec).
  // Where the motion is unknown (fewer than three tracked lines), the
  // spec's density holds.
  double hibernation_scene_density = 0.0;
  double hibernation_scene_speed_px_s = 30.0;
  // Texture under a hibernated line: a hibernated line stands still at its
  // last place. Where it was texture (a stroke or an edge of the ground that
  // the tracker took for a line), the ground moving on fires inside its band
  // and on both sides of it alike, and the line wakes again and again; a
  // true line that moves on fires on one side of it only. A HIBERNATED line
  // whose sparser flank (flank_px) held more than hibernated_max_flank
  // events per event of its own in a check interval, and at least
  // hibernated_min_flank, is deleted. Not while the scene's motion is slow
  // across the line (hibernation_scene_density's test): at the turns of a
  // wandering camera in a dense scene the lines around fire on both sides
  // of a still line. 0: off (spec).
  double hibernated_max_flank = 0.0;
  double hibernated_min_flank = 5.0;

  // Throws std::invalid_argument naming the parameter if a value is out of range.
  void validate() const;
};

// Name-based access, for --set and parameter files (pipeline/params_json.hpp
// reads those; JSON itself lives in io/).
// Throws std::invalid_argument for an unknown name or an unparsable value.
void set_param(Params& p, std::string_view name, std::string_view value);

struct ParamInfo {
  std::string name;
  std::string value;  // current value as text
  std::string help;
  std::string range;  // the accepted values, e.g. "0..90" or "> 0, <= 1e+06"; empty: any
  // An extension parameter at the spec's value: summaries leave it out, so a
  // run with the spec's behaviour writes the same summary as before the
  // extensions existed (reading back starts from the spec's values).
  bool spec_default = false;
};
// Every parameter in table order; `value` is also valid JSON (a number, or
// true / false).
std::vector<ParamInfo> list_params(const Params& p);

// Named starting points for the parameters: "paper" (the spec's behaviour,
// bit for bit; also Params{}) and "robust" (the extensions on). Parameter
// files and --set apply on top. Throws std::invalid_argument for an unknown
// name, listing the known ones.
Params preset_params(std::string_view name);
const std::vector<std::string>& preset_names();
// The preset the CLI, the API, the Python module and the ROS node start from
// when none is named: robust, which meets or beats paper on every target
// figure of docs/quality.md (within noise). Params{} stays the spec (paper).
inline constexpr const char* kDefaultPreset = "robust";

}  // namespace pltrack
