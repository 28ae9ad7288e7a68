#include "sim/truth.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "io/file.hpp"

namespace pltrack::sim {

std::optional<Segment> visible_part(const ImageLine& l, SensorSize sensor) {
  // Liang-Barsky clip of p + s d, s in [-half_length, half_length].
  double s0 = -l.half_length, s1 = l.half_length;
  const double lo[2] = {-0.5, -0.5};
  const double hi[2] = {sensor.width - 0.5, sensor.height - 0.5};
  const double p[2] = {l.p.x, l.p.y};
  const double d[2] = {l.d.x, l.d.y};
  for (int k = 0; k < 2; ++k) {
    if (std::fabs(d[k]) < 1e-12) {
      if (p[k] < lo[k] || p[k] > hi[k]) return std::nullopt;
      continue;
    }
    double a = (lo[k] - p[k]) / d[k], b = (hi[k] - p[k]) / d[k];
    if (a > b) std::swap(a, b);
    s0 = std::max(s0, a);
    s1 = std::min(s1, b);
  }
  if (!(s1 > s0)) return std::nullopt;
  return Segment{l.p + l.d * s0, l.p + l.d * s1};
}

std::vector<TruthTarget> truth_targets(const Scene& scene, double edge_min_width_px) {
  std::vector<TruthTarget> out;
  for (std::size_t i = 0; i < scene.lines.size(); ++i) {
    if (scene.lines[i].width_px >= edge_min_width_px) {
      out.push_back({i, -1});
      out.push_back({i, +1});
    } else {
      out.push_back({i, 0});
    }
  }
  return out;
}

TruthRow truth_row(const Scene& scene, const TruthTarget& target, int id, Micros t, double visible_min_px) {
  const std::size_t line = target.line;
  ImageLine l = scene.line_at(line, static_cast<double>(t) * 1e-6);
  l.p = l.p + l.n * (target.edge * scene.lines[line].width_px / 2);
  TruthRow r;
  r.t = t;
  r.line = id;
  r.theta = fold_angle(std::atan2(l.d.y, l.d.x));
  if (const auto seg = visible_part(l, scene.sensor)) {
    const Vec2 m = (seg->a + seg->b) * 0.5;
    r.x = m.x;
    r.y = m.y;
    r.length = seg->length();
  } else {
    const Vec2 c = scene.centre();
    const Vec2 m = l.p + l.d * l.d.dot(c - l.p);
    r.x = m.x;
    r.y = m.y;
  }
  r.visible = r.length >= visible_min_px && scene.lines[line].contrast > 0;
  return r;
}

void append_truth_csv(std::string& out, const TruthRow& r) {
  char buf[160];
  const int n = std::snprintf(buf, sizeof buf, "%lld,%d,%.3f,%.3f,%.6f,%.3f,%d\n", static_cast<long long>(r.t), r.line,
                              r.x, r.y, r.theta, r.length, r.visible ? 1 : 0);
  out.append(buf, static_cast<std::size_t>(n));
}

std::uint64_t write_truth_csv(const Scene& scene, Micros duration_us, Micros interval_us, double visible_min_px,
                              const std::string& path, double edge_min_width_px) {
  if (interval_us < 1) throw std::invalid_argument("truth interval must be >= 1 us");
  const bool edges = std::isfinite(edge_min_width_px);
  const std::vector<TruthTarget> targets = truth_targets(scene, edge_min_width_px);
  io::AtomicOutputFile f(path);
  std::string buf = edges ? kTruthCsvEdgeHeader : kTruthCsvHeader;
  std::uint64_t rows = 0;
  for (Micros t = 0; t <= duration_us; t += interval_us) {
    for (std::size_t i = 0; i < targets.size(); ++i) {
      append_truth_csv(buf, truth_row(scene, targets[i], static_cast<int>(i), t, visible_min_px));
      if (edges) {
        buf.pop_back();  // the row's newline
        char extra[48];
        const int n = std::snprintf(extra, sizeof extra, ",%zu,%d\n", targets[i].line, targets[i].edge);
        buf.append(extra, static_cast<std::size_t>(n));
      }
      ++rows;
    }
    if (buf.size() >= (1 << 20)) {
      f.write(buf);
      buf.clear();
    }
  }
  f.write(buf);
  f.commit();
  return rows;
}

}  // namespace pltrack::sim
