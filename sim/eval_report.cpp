// Evaluation, part 3 of 3: the figures as one JSON object (reading:
// eval_read.cpp; matching: evaluate.cpp).
#include "io/json.hpp"
#include "sim/evaluate.hpp"

namespace pltrack::sim {

std::string Quality::json(const EvalOptions& o) const {
  io::JsonObject j;
  j.add("mean_lifetime_s", mean_lifetime_s, 3)
      .add("median_lifetime_s", median_lifetime_s, 3)
      .add("ids_per_true_line", ids_per_true_line, 3)
      .add("id_switches", id_switches)
      .add("coverage", coverage, 4)
      .add("spurious_fraction", spurious_fraction, 4)
      .add("position_rmse_px", position_rmse_px, 3)
      .add("angle_rmse_deg", angle_rmse_deg, 3)
      .add("max_lifetime_s", max_lifetime_s, 3)
      .add("ids", ids)
      .add("true_ids", true_ids)
      .add("mean_true_lifetime_s", mean_true_lifetime_s, 3)
      .add("true_lines", true_lines)
      .add("lines_with_one_id", lines_with_one_id)
      .add("main_id_fraction", main_id_fraction, 4)
      .add("coverage_moving", coverage_moving, 4)
      .add("coverage_still", coverage_still, 4)
      .add("moving_pairs", moving_pairs)
      .add("still_pairs", still_pairs)
      .add("duplicate_fraction", duplicate_fraction, 4)
      .add("eval_ticks", eval_ticks)
      .add("visible_pairs", visible_pairs)
      .add("covered_pairs", covered_pairs)
      .add("track_rows", track_rows)
      .add("evaluated_rows", evaluated_rows)
      .add("matched_rows", matched_rows)
      .add("spurious_rows", spurious_rows)
      .add("duplicate_rows", duplicate_rows)
      .add("off_grid_rows", off_grid_rows)
      .add("hibernated_rows", hibernated_rows)
      .add("spurious_hibernated_rows", spurious_hibernated_rows);
  std::string arr = "[";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const LineQuality& l = lines[i];
    io::JsonObject lj;
    lj.add("line", l.line)
        .add("visible_ticks", l.visible_ticks)
        .add("covered_ticks", l.covered_ticks)
        .add("coverage", l.visible_ticks ? static_cast<double>(l.covered_ticks) / static_cast<double>(l.visible_ticks) : 0.0, 4)
        .add("ids", l.ids)
        .add("switches", l.switches)
        .add("main_id_fraction", l.main_id_fraction, 4)
        .add("position_rmse_px", l.position_rmse_px, 3)
        .add("angle_rmse_deg", l.angle_rmse_deg, 3);
    arr += (i ? ", " : "") + lj.str();
  }
  arr += "]";
  j.raw("lines", arr);
  io::JsonObject oj;
  oj.add("max_angle_deg", o.max_angle_deg, 3)
      .add("max_distance_px", o.max_distance_px, 3)
      .add("along_margin_px", o.along_margin_px, 3)
      .add("interval_us", static_cast<std::int64_t>(o.interval_us))
      .add("still_speed_px_s", o.still_speed_px_s, 3);
  j.raw("options", oj.str());
  return j.str();
}

}  // namespace pltrack::sim
