// Ground truth: where each true line is in the image, sampled on a fixed
// time grid, as the visible segment (its midpoint, angle and length).
#pragma once

#include <optional>
#include <string>

#include "core/events.hpp"
#include "sim/scene.hpp"

namespace pltrack::sim {

inline constexpr const char* kTruthCsvHeader = "t_us,line,x,y,theta_rad,length_px,visible\n";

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

TruthRow truth_row(const Scene& scene, std::size_t line, Micros t, double visible_min_px);
void append_truth_csv(std::string& out, const TruthRow& r);

// Writes rows at t = 0, interval, 2 interval, ... <= duration, every line per time.
// Returns the number of rows.
std::uint64_t write_truth_csv(const Scene& scene, Micros duration_us, Micros interval_us, double visible_min_px,
                              const std::string& path);

}  // namespace pltrack::sim
