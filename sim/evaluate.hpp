// Tracking quality against ground truth (docs/quality.md defines every
// figure): at every check tick, tracks are matched one-to-one to the true
// lines visible then; lifetimes, ID counts and switches, coverage,
// spurious tracks and position / angle errors follow.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/events.hpp"
#include "sim/truth.hpp"

namespace pltrack::sim {

struct TrackSample {
  Micros t = 0;
  std::int64_t id = -1;  // rows with id < 0 (INITIALIZING lines) are ignored
  double x = 0, y = 0;   // midpoint
  double theta = 0;      // direction angle, rad
  bool hibernated = false;  // state HIBERNATED (when the CSV has a state column)
};

// Reads a tracks CSV (columns t_us, id, x, y, theta_rad by name; others ignored).
std::vector<TrackSample> read_tracks_csv(const std::string& path);
// Reads a ground-truth CSV (t_us, line, x, y, theta_rad, length_px, visible).
std::vector<TruthRow> read_truth_csv(const std::string& path);

struct EvalOptions {
  double max_angle_deg = 3.0;     // match gate: undirected angle difference
  double max_distance_px = 3.0;   // match gate: track midpoint to the true infinite line
  double along_margin_px = 10.0;  // match gate: midpoint within the visible segment +- this, along it
  Micros interval_us = 20000;     // the tracker's check interval: the evaluation grid
  double still_speed_px_s = 5.0;  // a true line slower than this (across itself) counts as still
};

struct LineQuality {
  int line = 0;
  std::uint64_t visible_ticks = 0;
  std::uint64_t covered_ticks = 0;
  std::uint64_t ids = 0;            // distinct track IDs matched to it
  std::uint64_t switches = 0;
  double main_id_fraction = 0;      // covered ticks of its most frequent ID / covered ticks
  double position_rmse_px = 0;
  double angle_rmse_deg = 0;
};

struct Quality {
  std::uint64_t eval_ticks = 0;         // grid ticks inside the ground truth's time range
  std::uint64_t true_lines = 0;         // true lines visible at one tick at least
  std::uint64_t visible_pairs = 0;      // (tick, visible true line) pairs
  std::uint64_t covered_pairs = 0;      // ... with a matched track
  std::uint64_t track_rows = 0;         // rows with an ID, all
  std::uint64_t evaluated_rows = 0;     // rows on an evaluation tick
  std::uint64_t matched_rows = 0;
  std::uint64_t spurious_rows = 0;      // evaluated rows matched to no true line
  std::uint64_t duplicate_rows = 0;     // spurious rows within the gates of a true line taken by another track
  std::uint64_t off_grid_rows = 0;      // rows not on the grid or outside the truth's time range
  std::uint64_t hibernated_rows = 0;    // evaluated rows of HIBERNATED lines
  std::uint64_t spurious_hibernated_rows = 0;  // ... that matched no true line
  std::uint64_t ids = 0;
  double mean_lifetime_s = 0, median_lifetime_s = 0, max_lifetime_s = 0;
  std::uint64_t true_ids = 0;           // IDs matched on at least half of their evaluated rows
  double mean_true_lifetime_s = 0;
  double ids_per_true_line = 0;
  std::uint64_t lines_with_one_id = 0;
  double main_id_fraction = 0;          // mean over true lines of LineQuality::main_id_fraction
  std::uint64_t id_switches = 0;
  double coverage = 0, coverage_moving = 0, coverage_still = 0;
  std::uint64_t moving_pairs = 0, still_pairs = 0;
  double spurious_fraction = 0, duplicate_fraction = 0;
  double position_rmse_px = 0, angle_rmse_deg = 0;
  std::vector<LineQuality> lines;

  std::string json(const EvalOptions& options) const;
};

// Throws std::invalid_argument for bad options.
Quality evaluate(std::vector<TrackSample> tracks, const std::vector<TruthRow>& truth, const EvalOptions& options);

}  // namespace pltrack::sim
