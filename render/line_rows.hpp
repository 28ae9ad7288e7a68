// Lines to draw, streamed from a tracks CSV or a ground-truth CSV. Both are
// written in time order in groups (one row per line at each report time),
// so a frame at time t needs only the latest group at or before t: the
// reader keeps that group and one row of look-ahead, never the whole file.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/events.hpp"

namespace pltrack::sim {
class CsvTable;
}

namespace pltrack::render {

enum class LineKind : std::uint8_t { Active, Hibernated, Initializing, Truth };

struct LineRow {
  Micros t = 0;
  std::int64_t id = -1;  // track ID (-1: none yet) or true line index
  LineKind kind = LineKind::Active;
  double x = 0, y = 0;  // midpoint, sensor pixels
  double theta = 0;     // direction, rad
  double length = 0;    // px
  double vx = 0, vy = 0;  // px/s (tracks only; 0 when the file has none)
};

// Where a row is at time t >= row.t: moved along its velocity (a track
// row is reported every check interval; frames fall between reports).
LineRow at_time(const LineRow& row, Micros t);

class LineRowSource {
 public:
  enum class Kind { Tracks, Truth };
  // Tracks: columns t_us, id, state, x, y, theta_rad, length_px (vx_px_s,
  // vy_px_s if present). Truth: t_us, line, x, y, theta_rad, length_px,
  // visible (rows with visible = 0 are skipped). Throws io::InputError.
  LineRowSource(const std::string& path, Kind kind);
  ~LineRowSource();
  LineRowSource(const LineRowSource&) = delete;
  LineRowSource& operator=(const LineRowSource&) = delete;

  // The latest group with time <= t, or an empty list if none is, or if
  // that group is older than `max_age_us` (the lines it held are gone).
  // Calls must come with non-decreasing t. Throws io::InputError if the
  // file's times go backwards.
  const std::vector<LineRow>& at(Micros t, Micros max_age_us);

 private:
  bool read_row(LineRow& out);

  Kind kind_;
  std::unique_ptr<sim::CsvTable> csv_;
  std::size_t ct_ = 0, cid_ = 0, cstate_ = 0, cx_ = 0, cy_ = 0, ctheta_ = 0, clen_ = 0, cvis_ = 0;
  std::optional<std::size_t> cvx_, cvy_;
  std::vector<LineRow> group_;
  Micros group_t_ = 0;
  std::optional<LineRow> next_;  // first row after the current group
  bool done_ = false;
  const std::vector<LineRow> empty_;
};

}  // namespace pltrack::render
