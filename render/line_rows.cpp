#include "render/line_rows.hpp"

#include <cmath>

#include "io/input_error.hpp"
#include "sim/csv_table.hpp"

namespace pltrack::render {

LineRow at_time(const LineRow& row, Micros t) {
  LineRow r = row;
  const double dt = static_cast<double>(t - row.t) * 1e-6;
  r.x += row.vx * dt;
  r.y += row.vy * dt;
  return r;
}

LineRowSource::LineRowSource(const std::string& path, Kind kind)
    : kind_(kind), csv_(std::make_unique<sim::CsvTable>(path)) {
  sim::CsvTable& c = *csv_;
  ct_ = c.column("t_us");
  cx_ = c.column("x");
  cy_ = c.column("y");
  ctheta_ = c.column("theta_rad");
  clen_ = c.column("length_px");
  if (kind == Kind::Tracks) {
    cid_ = c.column("id");
    cstate_ = c.column("state");
    if (c.has_column("vx_px_s") && c.has_column("vy_px_s")) {
      cvx_ = c.column("vx_px_s");
      cvy_ = c.column("vy_px_s");
    }
  } else {
    cid_ = c.column("line");
    cvis_ = c.column("visible");
  }
}

LineRowSource::~LineRowSource() = default;

bool LineRowSource::read_row(LineRow& r) {
  sim::CsvTable& c = *csv_;
  while (c.next()) {
    r = LineRow{};
    r.t = c.integer(ct_);
    r.id = c.integer(cid_);
    r.x = c.number(cx_);
    r.y = c.number(cy_);
    r.theta = c.number(ctheta_);
    r.length = c.number(clen_);
    if (kind_ == Kind::Truth) {
      if (c.integer(cvis_) == 0) continue;
      r.kind = LineKind::Truth;
    } else {
      const std::string_view s = c.text(cstate_);
      if (s == "ACTIVE") {
        r.kind = LineKind::Active;
      } else if (s == "HIBERNATED") {
        r.kind = LineKind::Hibernated;
      } else if (s == "INITIALIZING") {
        r.kind = LineKind::Initializing;
      } else {
        throw io::InputError(c.path() + ":" + std::to_string(c.line_number()) + ": unknown state \"" +
                             std::string(s) + "\"");
      }
      if (cvx_) {
        r.vx = c.number(*cvx_);
        r.vy = c.number(*cvy_);
      }
    }
    if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.theta) || !std::isfinite(r.length)) {
      throw io::InputError(c.path() + ":" + std::to_string(c.line_number()) + ": non-finite value");
    }
    return true;
  }
  return false;
}

const std::vector<LineRow>& LineRowSource::at(Micros t, Micros max_age_us) {
  if (!next_ && !done_) {
    LineRow r;
    if (read_row(r)) {
      next_ = r;
    } else {
      done_ = true;
    }
  }
  // Move group by group while the next one has started by t.
  while (next_ && next_->t <= t) {
    group_.clear();
    group_t_ = next_->t;
    group_.push_back(*next_);
    next_.reset();
    LineRow r;
    while (read_row(r)) {
      if (r.t < group_t_) {
        throw io::InputError(csv_->path() + ":" + std::to_string(csv_->line_number()) +
                             ": t_us goes backwards (rows must be in time order)");
      }
      if (r.t != group_t_) {
        next_ = r;
        break;
      }
      group_.push_back(r);
    }
    if (!next_) done_ = true;
  }
  if (group_.empty() || group_t_ > t || t - group_t_ > max_age_us) return empty_;
  return group_;
}

}  // namespace pltrack::render
