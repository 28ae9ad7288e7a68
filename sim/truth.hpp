// Ground truth: where each true line is in the image, sampled on a fixed
// time grid, as the visible segment (its midpoint, angle and length).
// A true line is a scene line, or one edge of a wide one: a dark cable a
// few pixels wide fires on its two edges, with opposite polarities, and
// the tracker may follow each edge as a line of its own.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/events.hpp"
#include "sim/scene.hpp"

namespace pltrack::sim {

inline constexpr const char* kTruthCsvHeader = "t_us,line,x,y,theta_rad,length_px,visible\n";
// With edge truth (a scenario's edge_truth_min_px): which scene line
// ("cable") and which edge (-1 / +1: at -+ width / 2 along the normal, 0:
// the whole line) each true line is.
inline constexpr const char* kTruthCsvEdgeHeader = "t_us,line,x,y,theta_rad,length_px,visible,cable,edge\n";

struct TruthTarget {
  std::size_t line = 0;  // scene line
  int edge = 0;          // 0: the line itself; -1 / +1: its edge at -/+ width / 2 along the normal
};
// The true lines: every scene line, in order; one at least
// `edge_min_width_px` wide is two, its edges (-1 first).
std::vector<TruthTarget> truth_targets(const Scene& scene, double edge_min_width_px);

struct Segment {
  Vec2 a, b;
  double length() const { return (b - a).norm(); }
};

// The part of the line inside the sensor area [-0.5, W - 0.5] x [-0.5, H - 0.5]
// (pixel centres at integer coordinates), or nothing.
std::optional<Segment> visible_part(const ImageLine& line, SensorSize sensor);

struct TruthRow {
  Micros t = 0;
  int line = 0;
  double x = 0, y = 0;  // midpoint of the visible part (no visible part: the line's point closest to the image centre)
  double theta = 0;     // direction angle, (-pi/2, pi/2]
  double length = 0;    // length of the visible part, px
  bool visible = false; // visible length >= visible_min_px and the line has contrast
};

// `id`: the true line's number in the CSV (its index in truth_targets).
TruthRow truth_row(const Scene& scene, const TruthTarget& target, int id, Micros t, double visible_min_px);
inline TruthRow truth_row(const Scene& scene, std::size_t line, Micros t, double visible_min_px) {
  return truth_row(scene, TruthTarget{line, 0}, static_cast<int>(line), t, visible_min_px);
}
void append_truth_csv(std::string& out, const TruthRow& r);

// Writes rows at t = 0, interval, 2 interval, ... <= duration, every true
// line per time; with a finite edge_min_width_px, the cable and edge columns.
// Returns the number of rows.
std::uint64_t write_truth_csv(const Scene& scene, Micros duration_us, Micros interval_us, double visible_min_px,
                              const std::string& path, double edge_min_width_px = kInfinite);

}  // namespace pltrack::sim
