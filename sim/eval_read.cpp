// Evaluation, part 1 of 3: reading the tracks and ground-truth CSVs
// (matching: evaluate.cpp; the report: eval_report.cpp).
#include "io/input_error.hpp"
#include "sim/csv_table.hpp"
#include "sim/evaluate.hpp"

namespace pltrack::sim {

std::vector<TrackSample> read_tracks_csv(const std::string& path) {
  CsvTable csv(path);
  const std::size_t ct = csv.column("t_us"), ci = csv.column("id"), cx = csv.column("x"), cy = csv.column("y"),
                    ca = csv.column("theta_rad");
  const bool has_state = csv.has_column("state");
  const std::size_t cs = has_state ? csv.column("state") : 0;
  std::vector<TrackSample> out;
  while (csv.next()) {
    TrackSample s;
    s.t = csv.integer(ct);
    s.id = csv.integer(ci);
    s.x = csv.number(cx);
    s.y = csv.number(cy);
    s.theta = csv.number(ca);
    s.hibernated = has_state && csv.text(cs) == "HIBERNATED";
    if (!out.empty() && s.t < out.back().t) {
      throw io::InputError(path + ":" + std::to_string(csv.line_number()) + ": t_us goes backwards");
    }
    out.push_back(s);
  }
  return out;
}

std::vector<TruthRow> read_truth_csv(const std::string& path) {
  CsvTable csv(path);
  const std::size_t ct = csv.column("t_us"), cl = csv.column("line"), cx = csv.column("x"), cy = csv.column("y"),
                    ca = csv.column("theta_rad"), cn = csv.column("length_px"), cv = csv.column("visible");
  std::vector<TruthRow> out;
  while (csv.next()) {
    TruthRow r;
    r.t = csv.integer(ct);
    const std::int64_t line = csv.integer(cl);
    if (line < 0 || line > 1000000) {
      throw io::InputError(path + ":" + std::to_string(csv.line_number()) + ": line index out of range");
    }
    r.line = static_cast<int>(line);
    r.x = csv.number(cx);
    r.y = csv.number(cy);
    r.theta = csv.number(ca);
    r.length = csv.number(cn);
    const std::int64_t v = csv.integer(cv);
    if (v != 0 && v != 1) throw io::InputError(path + ":" + std::to_string(csv.line_number()) + ": visible must be 0 or 1");
    r.visible = v == 1;
    out.push_back(r);
  }
  if (out.empty()) throw io::InputError(path + ": no ground-truth rows");
  return out;
}

}  // namespace pltrack::sim
