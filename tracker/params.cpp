#include "tracker/params.hpp"

#include <charconv>
#include <cstdio>
#include <cmath>
#include <stdexcept>
#include <variant>

#include "tracker/unassigned_surface.hpp"

namespace pltrack {
namespace {

using Member = std::variant<Micros Params::*, int Params::*, double Params::*, bool Params::*>;

// The values a parameter accepts: lo..hi, lo excluded when lo_open.
struct Range {
  double lo = -1e300, hi = 1e300;
  bool lo_open = false;
  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && v <= hi; }
  std::string text() const;
};

constexpr Range kAny{};
constexpr Range kTime{0, 1e12};            // us: up to 11 days, far from overflowing Micros
// us: up to 16.7 minutes, the unassigned surface's limit (UnassignedSurface::kMaxAgeUs:
// it keeps 32-bit offsets, and forgets cells older than 2^30 us).
constexpr Range kChainAge{0, static_cast<double>(UnassignedSurface::kMaxAgeUs)};
constexpr Range kLength{0, 1e6};           // px, >= 0
constexpr Range kPositive{0, 1e6, true};   // px or a factor, > 0
constexpr Range kAngle{0, 90};             // deg, undirected

struct Entry {
  const char* name;
  Member member;
  const char* help;
  Range range = kAny;
  bool extension = false;  // not in the spec: Params{} holds the spec's behaviour
};

std::string Range::text() const {
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(buf);
  };
  return (lo_open ? "> " : "") + num(lo) + (lo_open ? ", <= " : "..") + num(hi);
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = {
      {"refractory_same_us", &Params::refractory_same_us, "reject an event this soon after one of the same polarity at its pixel", kTime},
      {"refractory_opposite_us", &Params::refractory_opposite_us, "... after one of the opposite polarity", kTime},
      {"neighbourhood_size", &Params::neighbourhood_size, "side of the neighbourhood window (odd, px)", {1, 31}},
      {"neighbourhood_max_age_us", &Params::neighbourhood_max_age_us, "a neighbour counts if its last event is at most this old", kTime},
      {"neighbourhood_min_count", &Params::neighbourhood_min_count, "neighbours needed to pass the filter", {0, 960}},
      {"chain_max_age_us", &Params::chain_max_age_us, "unassigned events at most this old can join a chain", kChainAge},
      {"chain_max_events", &Params::chain_max_events, "chain growth stops at this many events", {2, 1000}},
      {"chain_min_events", &Params::chain_min_events, "a chain needs this many events to become a cluster", {2, 1000}},
      {"chain_fit_tolerance_px", &Params::chain_fit_tolerance_px, "every chain event within this distance of its line fit", kLength},
      {"cluster_add_distance_px", &Params::cluster_add_distance_px, "max distance of an event to a cluster's line", kPositive},
      {"cluster_midpoint_factor", &Params::cluster_midpoint_factor, "max distance to the centroid, in cluster lengths", kPositive},
      {"cluster_merge_angle_deg", &Params::cluster_merge_angle_deg, "clusters matched by one event merge below this angle", kAngle},
      {"cluster_cleanup_age_us", &Params::cluster_cleanup_age_us, "cluster events older than this are dropped at checks", kTime},
      {"cluster_deletion_age_us", &Params::cluster_deletion_age_us, "a cluster whose newest event is older is deleted", kTime},
      {"cluster_min_events", &Params::cluster_min_events, "a cluster with fewer events is deleted at checks", {1, 1e9}},
      {"promotion_eigenvalue", &Params::promotion_eigenvalue, "promotion needs the smallest (x,y,t_ms) eigenvalue below this", kPositive},
      {"promotion_min_events", &Params::promotion_min_events, "promotion is tried once a cluster holds more events", {2, 1e9}},
      {"promotion_min_length_px", &Params::promotion_min_length_px, "promotion waits until the cluster is this long", kLength},
      {"line_add_distance_px", &Params::line_add_distance_px, "max distance of an event to a line", kPositive},
      {"line_reach_px", &Params::line_reach_px, "a line accepts events up to half its length plus this from its midpoint", kLength},
      {"init_period_us", &Params::init_period_us, "initialization period of a new line", kTime},
      {"init_min_length_px", &Params::init_min_length_px, "connected length needed to become ACTIVE", kLength},
      {"bin_px", &Params::bin_px, "bin size of the connected-length and trim projections", {0, 1e4, true}},
      {"init_max_empty_bins", &Params::init_max_empty_bins, "empty bins a connected run may bridge during initialization", {0, 1e6}},
      {"line_merge_angle_deg", &Params::line_merge_angle_deg, "lines merge below this angle ...", kAngle},
      {"line_merge_distance_px", &Params::line_merge_distance_px, "... and this distance of B's midpoint to A's line", kLength},
      {"line_merge_gap_px", &Params::line_merge_gap_px, "... overlapping, or their events end to end with a gap up to this (spec: overlap only)", kLength},
      {"hibernation", &Params::hibernation, "enable hibernation (false: the Everding-style baseline)", kAny},
      {"hibernation_density", &Params::hibernation_density, "events per px within the window below which a line hibernates", {0, 1e6}},
      {"hibernation_window_us", &Params::hibernation_window_us, "age window of the hibernation density", kTime},
      {"max_hibernation_us", &Params::max_hibernation_us, "a line hibernated longer is deleted", kTime},
      {"line_cleanup_age_us", &Params::line_cleanup_age_us, "events of ACTIVE/INITIALIZING lines older than this are dropped", kTime},
      {"line_deletion_age_us", &Params::line_deletion_age_us, "an ACTIVE line without a new event for this long is deleted", kTime},
      {"line_min_length_px", &Params::line_min_length_px, "an ACTIVE line shorter than this is deleted", kLength},
      {"trim_gap_px", &Params::trim_gap_px, "ACTIVE lines are cut at gaps longer than this", kLength},
      {"degenerate_normal_xy", &Params::degenerate_normal_xy, "a line fit with n_x^2+n_y^2 below this is degenerate", {0, 1}},
      {"refit_interval_us", &Params::refit_interval_us, "geometry refresh grid", {0, 1e12, true}},
      {"check_interval_us", &Params::check_interval_us, "periodic check grid (a multiple of the refit interval)", {0, 1e12, true}},
      {"flush_final_check", &Params::flush_final_check, "run one more check tick after the last event", kAny},
      {"output_initializing", &Params::output_initializing, "also write INITIALIZING lines to the tracks (id -1)", kAny},
      {"id_handover", &Params::id_handover, "extension: a new ACTIVE line inherits the ID of a lost line it continues", kAny, true},
      {"handover_angle_deg", &Params::handover_angle_deg, "... directions within this angle", kAngle, true},
      {"handover_distance_px", &Params::handover_distance_px, "... position (predicted back to the lost line's last event) within this of its line", kLength, true},
      {"handover_age_us", &Params::handover_age_us, "... a deleted line's ID stays available this long", kTime, true},
      {"handover_stale_us", &Params::handover_stale_us, "... a live line gives its ID once without events this long", kTime, true},
      {"handover_scene_motion", &Params::handover_scene_motion, "... a deleted line is also carried forward by the scene's common motion (translation and roll of the tracked lines)", kAny, true},
      {"handover_scene_distance_px", &Params::handover_scene_distance_px, "... the position gate around the carried line, px", kPositive, true},
      {"handover_scene_age_us", &Params::handover_scene_age_us, "... how long a deleted line's ID stays available that way", kTime, true},
      {"birth_join_distance_px", &Params::birth_join_distance_px, "extension: a promotion this close to an aligned, overlapping line joins it (0: off)", kLength, true},
      {"birth_join_min_dv_px_s", &Params::birth_join_min_dv_px_s, "... only when their speeds across the line differ by this, px/s (0: any)", kLength, true},
      {"motion_rotation", &Params::motion_rotation, "extension: line fits also model the angle's rate (turning lines)", kAny, true},
      {"motion_acceleration", &Params::motion_acceleration, "extension: line fits also model the acceleration across the line (reversals)", kAny, true},
      {"motion_min_events", &Params::motion_min_events, "... the motion model needs this many events", {5, 1e9}, true},
      {"motion_min_span_us", &Params::motion_min_span_us, "... spanning at least this time", kTime, true},
      {"motion_max_turn_deg", &Params::motion_max_turn_deg, "... a predicted turn beyond this keeps the plane fit", kAngle, true},
      {"motion_max_shift_px", &Params::motion_max_shift_px, "... a predicted shift from the plane's prediction beyond this keeps the plane fit", kLength, true},
      {"motion_min_t", &Params::motion_min_t, "... a rotation or acceleration term smaller than this many standard errors is left out (0: kept)", kLength, true},
      {"motion_reanchor_px", &Params::motion_reanchor_px, "... where the recent events lie on average this far across from the plane's prediction, speed and position come from the newest events alone (0: off)", kLength, true},
      {"motion_reanchor_recent_us", &Params::motion_reanchor_recent_us, "... the recent events: those of this last time before the newest", kTime, true},
      {"motion_reanchor_fit_us", &Params::motion_reanchor_fit_us, "... the newest events then fitted: those of this last time", kTime, true},
      {"motion_reanchor_min_events", &Params::motion_reanchor_min_events, "... the test needs this many recent events", {1, 1e9}, true},
      {"stall_share", &Params::stall_share, "extension: a moving line whose recent events are fewer than this share of its rate's stands at its newest events, as a hibernated one does (0: off)", {0, 1}, true},
      {"stall_us", &Params::stall_us, "... recent: within this last time", kTime, true},
      {"stall_min_expected", &Params::stall_min_expected, "... only where its rate predicts at least this many events there", kLength, true},
      {"stall_newest", &Params::stall_newest, "... it stands at the mean offset of this many newest events", {1, 1e9}, true},
      {"stall_ahead_px", &Params::stall_ahead_px, "... not where those lie this far ahead of the plane's prediction (a line falling behind an edge that speeds up)", kLength, true},
      {"line_merge_evidence_px", &Params::line_merge_evidence_px, "extension: two lines with IDs that pass the merge test stay apart where their newest events lie this far apart across the first (0: off)", kLength, true},
      {"line_merge_evidence_events", &Params::line_merge_evidence_events, "... a line's newest events: this many, brought to the check's time at its speed", {1, 1e9}, true},
      {"init_min_occupancy", &Params::init_min_occupancy, "extension: a line becomes ACTIVE only if this fraction of its connected run's bins holds events (0: off)", {0, 1}, true},
      {"bridge_crossings", &Params::bridge_crossings, "extension: the trim of an ACTIVE line bridges the gap where a line with an ID crosses it (both drop the events there)", kAny, true},
      {"flank_px", &Params::flank_px, "... unmatched events up to this far beyond a line's band count as its flanks (centre_correction, clutter_max_flank, init_retry_us, hibernated_max_flank)", kPositive, true},
      {"centre_correction", &Params::centre_correction, "extension: a line with flank events on one side only reports the middle of both edges (wide lines)", kAny, true},
      {"centre_min_ratio", &Params::centre_min_ratio, "... that side holds at least this many events per event of the line in the check interval", kPositive, true},
      {"clutter_max_flank", &Params::clutter_max_flank, "extension: an initializing line whose sparser flank held more events per event of its own than this is not activated (0: off)", kLength, true},
      {"init_retry_us", &Params::init_retry_us, "extension: an initializing line that fails at the end of its period, with almost no flank events, stays initializing and is tested again at every check, up to this long (0: off)", kTime, true},
      {"init_retry_max_flank", &Params::init_retry_max_flank, "... its sparser flank held at most this many events per event of its own", kLength, true},
      {"hibernation_scene_density", &Params::hibernation_scene_density, "extension: while the scene moves a line across itself slower than hibernation_scene_speed_px_s, it hibernates below this density (0: off)", {0, 1e6}, true},
      {"hibernation_scene_speed_px_s", &Params::hibernation_scene_speed_px_s, "... that speed, px/s", kLength, true},
      {"hibernated_max_flank", &Params::hibernated_max_flank, "extension: a hibernated line whose sparser flank held more events per event of its own than this in a check interval is deleted: texture moving under it (0: off)", kLength, true},
      {"hibernated_min_flank", &Params::hibernated_min_flank, "... and at least this many events", kLength, true},
  };
  return table;
}

const Entry* find_entry(std::string_view name) {
  for (const auto& e : entries()) {
    if (name == e.name) return &e;
  }
  return nullptr;
}

template <class T>
bool parse_number(std::string_view s, T& out) {
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

// Shortest text that reads back to the same double.
std::string format_double(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string value_text(const Params& p, const Member& m) {
  return std::visit(
      [&](auto member) -> std::string {
        using T = std::remove_cvref_t<decltype(p.*member)>;
        if constexpr (std::is_same_v<T, bool>) {
          return (p.*member) ? "true" : "false";
        } else if constexpr (std::is_same_v<T, double>) {
          return format_double(p.*member);
        } else {
          return std::to_string(p.*member);
        }
      },
      m);
}

}  // namespace

void set_param(Params& p, std::string_view name, std::string_view value) {
  const Entry* e = find_entry(name);
  if (!e) throw std::invalid_argument("unknown parameter \"" + std::string(name) + "\" (see `pltrack params`)");
  const auto bad = [&] {
    return std::invalid_argument("parameter " + std::string(name) + ": cannot parse value \"" + std::string(value) + "\"");
  };
  std::visit(
      [&](auto member) {
        using T = std::remove_cvref_t<decltype(p.*member)>;
        if constexpr (std::is_same_v<T, bool>) {
          if (value == "true" || value == "1" || value == "on") {
            p.*member = true;
          } else if (value == "false" || value == "0" || value == "off") {
            p.*member = false;
          } else {
            throw bad();
          }
        } else {
          T v{};
          if (!parse_number(value, v)) throw bad();
          if constexpr (std::is_same_v<T, double>) {
            if (!std::isfinite(v)) throw bad();
          }
          p.*member = v;
        }
      },
      e->member);
}

std::vector<ParamInfo> list_params(const Params& p) {
  std::vector<ParamInfo> out;
  static const Params spec;
  for (const auto& e : entries()) {
    std::string v = value_text(p, e.member);
    const bool at_spec = e.extension && v == value_text(spec, e.member);
    out.push_back({e.name, std::move(v), e.help, e.range.contains(-1e300) ? "" : e.range.text(), at_spec});
  }
  return out;
}

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = {"paper", "robust"};
  return names;
}

Params preset_params(std::string_view name) {
  Params p;  // the spec's values
  if (name == "paper") return p;
  if (name == "robust") {
    p.id_handover = true;
    p.birth_join_distance_px = 10.0;
    p.birth_join_min_dv_px_s = 30.0;
    // A longer memory of the neighbourhood filter (§3, spec 70 ms): in slow
    // passes (a few px/s) a line's pixels fire too rarely for 3 neighbours
    // within 70 ms, so most of its events were filtered out.
    p.neighbourhood_max_age_us = 150000;
    // Lines that turn (camera roll) or reverse: fit the angle's rate and the
    // acceleration across the line, where significant.
    p.motion_rotation = true;
    p.motion_acceleration = true;
    p.motion_min_t = 5.0;
    // Sharp changes of speed and stops (reversals, a drone holding a cable
    // in view): the newest events say where the line is.
    p.motion_reanchor_px = 0.6;
    p.stall_share = 0.25;
    // Wide cables: the two edge lines' predictions cross at a turn while
    // their events stay apart; the events decide.
    p.line_merge_evidence_px = 3.25;
    // Clutter: texture lined up by chance is a chain of blobs, a line's
    // events cover its whole length.
    p.init_min_occupancy = 0.85;
    // Crossings (dense scenes): the trim does not cut a line where another crosses it.
    p.bridge_crossings = true;
    // Wide lines (ropes): report the middle of the two edges.
    p.centre_correction = true;
    // Segments lost while the camera moves on: carry them with the scene.
    p.handover_scene_motion = true;
    // Clutter: texture edges lie among texture events, on both sides.
    p.clutter_max_flank = 0.4;
    p.handover_scene_age_us = 3000000;
    // Lines that the scene's motion stops moving across themselves (the
    // turns of a wandering camera) hibernate before the trim cuts them apart.
    p.hibernation_scene_density = 0.4;
    // Texture that the tracker took for a line and that hibernated: the
    // ground moving under it fires on both of its sides.
    p.hibernated_max_flank = 0.5;
    // init_retry_us stays off: on dense-64 it gains little coverage (0.748
    // to 0.757) and costs texture-clutter's held-out seeds spurious time
    // (mean 0.088 to 0.100, seed 6 0.125 to 0.200; docs/quality.md).
    return p;
  }
  std::string known;
  for (const std::string& n : preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown preset \"" + std::string(name) + "\" (known: " + known + ")");
}

void Params::validate() const {
  for (const Entry& e : entries()) {
    const double v = std::visit([&](auto member) { return static_cast<double>(this->*member); }, e.member);
    if (!e.range.contains(v)) {
      throw std::invalid_argument(std::string("invalid parameters: ") + e.name + " = " + value_text(*this, e.member) +
                                  " is outside its range " + e.range.text());
    }
  }
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("invalid parameters: ") + what);
  };
  // Rules between parameters (each one's own range is in the table).
  require(neighbourhood_size % 2 == 1, "neighbourhood_size must be odd");
  require(neighbourhood_min_count <= neighbourhood_size * neighbourhood_size - 1,
          "neighbourhood_min_count must be at most the number of neighbours (neighbourhood_size^2 - 1)");
  require(chain_min_events <= chain_max_events, "chain_min_events must be <= chain_max_events");
  require(check_interval_us % refit_interval_us == 0,
          "check_interval_us must be a positive multiple of refit_interval_us");
}

}  // namespace pltrack
