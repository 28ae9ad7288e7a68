// pltrack evaluate: tracking quality of a tracks CSV against ground truth.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "apps/commands.hpp"
#include "io/file.hpp"
#include "sim/evaluate.hpp"

namespace pltrack::cli {

namespace {

double number_option(Args& args, const char* name, double fallback) {
  const auto v = args.value(name);
  if (!v) return fallback;
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(v->c_str(), &end);
  if (v->empty() || end != v->c_str() + v->size() || errno == ERANGE) {
    throw UsageError(std::string("bad ") + name + " \"" + *v + "\"");
  }
  return d;
}

}  // namespace

int cmd_evaluate(Args& args) {
  sim::EvalOptions o;
  const auto tracks = args.value("--tracks");
  const auto truth = args.value("--truth");
  const std::string summary = args.value("--summary").value_or("");
  o.max_angle_deg = number_option(args, "--max-angle-deg", o.max_angle_deg);
  o.max_distance_px = number_option(args, "--max-distance-px", o.max_distance_px);
  o.along_margin_px = number_option(args, "--along-margin-px", o.along_margin_px);
  o.still_speed_px_s = number_option(args, "--still-speed", o.still_speed_px_s);
  const double interval = number_option(args, "--interval-us", static_cast<double>(o.interval_us));
  args.positionals(0, 0);
  if (!tracks || !truth) throw UsageError("--tracks T.csv and --truth G.csv are required");
  if (!(interval >= 1) || interval != static_cast<double>(static_cast<Micros>(interval))) {
    throw UsageError("--interval-us must be a positive integer");
  }
  o.interval_us = static_cast<Micros>(interval);
  if (!(o.max_angle_deg > 0) || !(o.max_distance_px > 0) || !(o.along_margin_px >= 0)) {
    throw UsageError("the gates must be > 0");
  }
  const sim::Quality q = sim::evaluate(sim::read_tracks_csv(*tracks), sim::read_truth_csv(*truth), o);
  const std::string json = q.json(o);
  if (!summary.empty()) io::write_file_atomic(summary, json + "\n");
  std::printf("%s\n", json.c_str());
  return 0;
}

}  // namespace pltrack::cli
