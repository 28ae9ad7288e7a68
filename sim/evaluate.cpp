// Evaluation, part 2 of 3: tracks matched one-to-one to the true lines at
// every grid tick, and the figures that follow (reading: eval_read.cpp;
// the report: eval_report.cpp).
#include "sim/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "sim/vec2.hpp"

namespace pltrack::sim {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct TruthState {
  bool available = false;
  bool visible = false;
  Vec2 m;
  double theta = 0;
  double length = 0;
  double speed = 0;  // across the line, px/s
};

double across(const TruthRow& a, const TruthRow& b) {
  // Distance of b's midpoint to a's line.
  const Vec2 d = unit(a.theta);
  const Vec2 r{b.x - a.x, b.y - a.y};
  return std::fabs(d.x * r.y - d.y * r.x);
}

TruthState state_at(const std::vector<TruthRow>& s, Micros t) {
  TruthState st;
  if (s.empty() || t < s.front().t || t > s.back().t) return st;
  const auto it = std::lower_bound(s.begin(), s.end(), t, [](const TruthRow& r, Micros v) { return r.t < v; });
  const std::size_t k = static_cast<std::size_t>(it - s.begin());
  std::size_t a, b;
  st.available = true;
  if (s[k].t == t) {
    st.visible = s[k].visible;
    st.m = {s[k].x, s[k].y};
    st.theta = s[k].theta;
    st.length = s[k].length;
    a = k > 0 ? k - 1 : k;
    b = k + 1 < s.size() ? k + 1 : k;
  } else {
    a = k - 1;
    b = k;
    const double w = static_cast<double>(t - s[a].t) / static_cast<double>(s[b].t - s[a].t);
    st.visible = (w < 0.5 ? s[a] : s[b]).visible;
    st.m = {s[a].x + (s[b].x - s[a].x) * w, s[a].y + (s[b].y - s[a].y) * w};
    st.theta = fold_angle(s[a].theta + fold_angle(s[b].theta - s[a].theta) * w);
    st.length = s[a].length + (s[b].length - s[a].length) * w;
  }
  if (a != b) st.speed = across(s[a], s[b]) / (static_cast<double>(s[b].t - s[a].t) * 1e-6);
  return st;
}

struct IdStat {
  Micros first = 0, last = 0;
  std::uint64_t evaluated = 0, matched = 0;
};

struct LineAcc {
  std::uint64_t visible = 0, covered = 0, switches = 0;
  std::int64_t last_id = -1;
  std::map<std::int64_t, std::uint64_t> id_ticks;
  double sq_pos = 0, sq_ang = 0;
};

Micros floor_div(Micros a, Micros b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0)) ? 1 : 0); }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : (v[h - 1] + v[h]) / 2.0;
}

}  // namespace

Quality evaluate(std::vector<TrackSample> tracks, const std::vector<TruthRow>& truth, const EvalOptions& o) {
  if (!(o.max_angle_deg > 0) || !(o.max_distance_px > 0) || o.interval_us < 1 || !(o.along_margin_px >= 0)) {
    throw std::invalid_argument("evaluate: gates must be > 0 and the interval >= 1 us");
  }
  std::erase_if(tracks, [](const TrackSample& s) { return s.id < 0; });
  std::stable_sort(tracks.begin(), tracks.end(),
                   [](const TrackSample& a, const TrackSample& b) { return a.t != b.t ? a.t < b.t : a.id < b.id; });

  std::map<int, std::vector<TruthRow>> by_line;
  Micros tmin = 0, tmax = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    by_line[truth[i].line].push_back(truth[i]);
    tmin = i == 0 ? truth[i].t : std::min(tmin, truth[i].t);
    tmax = i == 0 ? truth[i].t : std::max(tmax, truth[i].t);
  }
  for (auto& [line, rows] : by_line) {
    std::stable_sort(rows.begin(), rows.end(), [](const TruthRow& a, const TruthRow& b) { return a.t < b.t; });
    for (std::size_t k = 1; k < rows.size(); ++k) {
      if (rows[k].t == rows[k - 1].t) {
        throw std::invalid_argument("ground truth: line " + std::to_string(line) + " has two rows at t_us " +
                                    std::to_string(rows[k].t));
      }
    }
  }

  Quality q;
  std::map<std::int64_t, IdStat> ids;
  for (const TrackSample& s : tracks) {
    auto [it, fresh] = ids.try_emplace(s.id);
    if (fresh) it->second.first = s.t;
    it->second.last = s.t;
  }
  q.track_rows = tracks.size();

  std::vector<LineAcc> acc(by_line.size());
  std::vector<int> line_ids;
  for (const auto& [line, rows] : by_line) line_ids.push_back(line);

  const Micros I = o.interval_us;
  const Micros anchor = tracks.empty() ? tmin : tracks.front().t;
  const Micros g0 = anchor + (floor_div(tmin - anchor, I) + ((tmin - anchor) % I != 0 ? 1 : 0)) * I;
  const double max_angle = o.max_angle_deg / kRadToDeg;
  double sq_pos = 0, sq_ang = 0;
  std::size_t j = 0;
  std::vector<TruthState> states(by_line.size());
  struct Cand {
    double cost;
    std::size_t track;
    std::size_t line;
    double dist, ang;
  };
  std::vector<Cand> cands;
  std::vector<bool> track_taken, line_taken;
  for (Micros g = g0; g <= tmax; g += I) {
    ++q.eval_ticks;
    while (j < tracks.size() && tracks[j].t < g) {
      ++q.off_grid_rows;
      ++j;
    }
    const std::size_t first = j;
    while (j < tracks.size() && tracks[j].t == g) ++j;
    const std::size_t n_tracks = j - first;
    std::size_t li = 0;
    for (const auto& [line, rows] : by_line) states[li++] = state_at(rows, g);

    cands.clear();
    for (std::size_t a = 0; a < n_tracks; ++a) {
      const TrackSample& s = tracks[first + a];
      for (std::size_t l = 0; l < states.size(); ++l) {
        const TruthState& st = states[l];
        if (!st.available || !st.visible) continue;
        const double ang = line_angle_diff(s.theta, st.theta);
        if (!(ang < max_angle)) continue;
        const Vec2 d = unit(st.theta);
        const Vec2 r{s.x - st.m.x, s.y - st.m.y};
        const double dist = std::fabs(d.x * r.y - d.y * r.x);
        if (!(dist < o.max_distance_px)) continue;
        if (std::fabs(d.dot(r)) > st.length / 2 + o.along_margin_px) continue;
        cands.push_back({dist / o.max_distance_px + ang / max_angle, a, l, dist, ang});
      }
    }
    std::sort(cands.begin(), cands.end(), [&](const Cand& x, const Cand& y) {
      if (x.cost != y.cost) return x.cost < y.cost;
      if (tracks[first + x.track].id != tracks[first + y.track].id) return tracks[first + x.track].id < tracks[first + y.track].id;
      return x.line < y.line;
    });
    track_taken.assign(n_tracks, false);
    line_taken.assign(states.size(), false);
    std::vector<bool> in_gate(n_tracks, false);
    // Pass 0 keeps last tick's correspondences that are still within the
    // gates (as CLEAR-MOT does: a duplicate never steals a line from the
    // track that had it); pass 1 matches the rest greedily by cost.
    for (int pass = 0; pass < 2; ++pass) {
      for (const Cand& c : cands) {
        in_gate[c.track] = true;
        if (track_taken[c.track] || line_taken[c.line]) continue;
        const std::int64_t id = tracks[first + c.track].id;
        LineAcc& la = acc[c.line];
        if (pass == 0 && la.last_id != id) continue;
        track_taken[c.track] = line_taken[c.line] = true;
        ++la.covered;
        ++la.id_ticks[id];
        if (la.last_id >= 0 && la.last_id != id) ++la.switches;
        la.last_id = id;
        la.sq_pos += c.dist * c.dist;
        la.sq_ang += c.ang * c.ang;
        sq_pos += c.dist * c.dist;
        sq_ang += c.ang * c.ang;
        ++ids[id].matched;
        ++q.matched_rows;
      }
    }
    for (std::size_t a = 0; a < n_tracks; ++a) {
      ++ids[tracks[first + a].id].evaluated;
      ++q.evaluated_rows;
      const bool hib = tracks[first + a].hibernated;
      q.hibernated_rows += hib ? 1 : 0;
      if (!track_taken[a]) {
        ++q.spurious_rows;
        q.spurious_hibernated_rows += hib ? 1 : 0;
        if (in_gate[a]) ++q.duplicate_rows;
      }
    }
    for (std::size_t l = 0; l < states.size(); ++l) {
      if (!states[l].available || !states[l].visible) continue;
      ++acc[l].visible;
      ++q.visible_pairs;
      const bool moving = states[l].speed >= o.still_speed_px_s;
      (moving ? q.moving_pairs : q.still_pairs) += 1;
      if (line_taken[l]) {
        ++q.covered_pairs;
        if (moving) q.coverage_moving += 1;
        else q.coverage_still += 1;
      }
    }
  }
  q.off_grid_rows += tracks.size() - j;

  auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
  q.coverage = ratio(static_cast<double>(q.covered_pairs), static_cast<double>(q.visible_pairs));
  q.coverage_moving = ratio(q.coverage_moving, static_cast<double>(q.moving_pairs));
  q.coverage_still = ratio(q.coverage_still, static_cast<double>(q.still_pairs));
  q.spurious_fraction = ratio(static_cast<double>(q.spurious_rows), static_cast<double>(q.evaluated_rows));
  q.duplicate_fraction = ratio(static_cast<double>(q.duplicate_rows), static_cast<double>(q.evaluated_rows));
  q.position_rmse_px = std::sqrt(ratio(sq_pos, static_cast<double>(q.matched_rows)));
  q.angle_rmse_deg = std::sqrt(ratio(sq_ang, static_cast<double>(q.matched_rows))) * kRadToDeg;

  std::vector<double> life, true_life;
  for (const auto& [id, s] : ids) {
    const double l = static_cast<double>(s.last - s.first) * 1e-6;
    life.push_back(l);
    if (s.evaluated > 0 && 2 * s.matched >= s.evaluated) true_life.push_back(l);
  }
  q.ids = life.size();
  q.true_ids = true_life.size();
  auto mean = [](const std::vector<double>& v) {
    double sum = 0;
    for (const double x : v) sum += x;
    return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
  };
  q.mean_lifetime_s = mean(life);
  q.median_lifetime_s = median(life);
  q.max_lifetime_s = life.empty() ? 0.0 : *std::max_element(life.begin(), life.end());
  q.mean_true_lifetime_s = mean(true_life);

  std::uint64_t id_sum = 0;
  for (std::size_t l = 0; l < acc.size(); ++l) {
    const LineAcc& a = acc[l];
    LineQuality lq;
    lq.line = line_ids[l];
    lq.visible_ticks = a.visible;
    lq.covered_ticks = a.covered;
    lq.ids = a.id_ticks.size();
    lq.switches = a.switches;
    std::uint64_t best = 0;
    for (const auto& [id, n] : a.id_ticks) best = std::max(best, n);
    lq.main_id_fraction = ratio(static_cast<double>(best), static_cast<double>(a.covered));
    lq.position_rmse_px = std::sqrt(ratio(a.sq_pos, static_cast<double>(a.covered)));
    lq.angle_rmse_deg = std::sqrt(ratio(a.sq_ang, static_cast<double>(a.covered))) * kRadToDeg;
    q.id_switches += a.switches;
    if (a.visible > 0) {
      ++q.true_lines;
      id_sum += lq.ids;
      if (lq.ids == 1) ++q.lines_with_one_id;
      q.main_id_fraction += lq.main_id_fraction;
    }
    q.lines.push_back(lq);
  }
  q.ids_per_true_line = ratio(static_cast<double>(id_sum), static_cast<double>(q.true_lines));
  q.main_id_fraction = ratio(q.main_id_fraction, static_cast<double>(q.true_lines));
  return q;
}

}  // namespace pltrack::sim
