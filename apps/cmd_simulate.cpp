// pltrack simulate: an event-camera simulation of a scenario, with ground truth.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "apps/commands.hpp"
#include "apps/progress.hpp"
#include "io/file.hpp"
#include "io/sensor.hpp"
#include "sim/sim_run.hpp"

namespace pltrack::cli {

namespace {

void list_scenarios() {
  for (const sim::ScenarioInfo& s : sim::scenario_list()) {
    std::printf("%s: %s\n", s.name.c_str(), s.summary.c_str());
    const sim::SimParams params = sim::scenario_params(s.name);
    for (const sim::SimParam& p : params.all()) {
      std::printf("    %-20s %-10g %s\n", p.name.c_str(), p.value, p.help.c_str());
    }
    std::printf("\n");
  }
}

double parse_double(const std::string& opt, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    throw UsageError("bad " + opt + " \"" + text + "\"");
  }
  return v;
}

}  // namespace

int cmd_simulate(Args& args) {
  if (args.flag("--list")) {
    args.positionals(0, 0);
    list_scenarios();
    return 0;
  }
  sim::SimRunOptions o;
  if (auto s = args.value("--seed")) {
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(s->c_str(), &end, 10);
    if (s->empty() || (*s)[0] == '-' || end != s->c_str() + s->size() || errno == ERANGE) {
      throw UsageError("bad --seed \"" + *s + "\" (a non-negative integer)");
    }
    o.seed = v;
  }
  if (auto d = args.value("--duration")) {
    o.duration_s = parse_double("--duration", *d);
    if (!(*o.duration_s > 0)) throw UsageError("--duration must be > 0");
  }
  if (auto s = args.value("--sensor")) {
    const auto sensor = io::parse_sensor(*s);
    if (!sensor) throw UsageError("bad --sensor \"" + *s + "\": " + io::sensor_names_help());
    o.sensor = *sensor;
  }
  for (const std::string& kv : args.values("--set")) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw UsageError("--set expects name=value, got \"" + kv + "\"");
    o.sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  o.events_path = args.value("--out").value_or("");
  o.truth_path = args.value("--truth").value_or("");
  const std::string summary = args.value("--summary").value_or("");
  const bool quiet = args.flag("--quiet");
  o.scenario = args.positionals(1, 1)[0];
  if (o.events_path.empty()) throw UsageError("--out EVENTS (.bin or .txt) is required");

  Progress progress("", quiet);
  o.progress = [&](std::uint64_t events, double fraction) { progress.update(events, fraction); };
  sim::SimRunResult r;
  try {
    r = sim::simulate_files(o);
    progress.done();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (!summary.empty()) io::write_file_atomic(summary, r.summary_json + "\n");
  if (!quiet) {
    std::fprintf(stderr, "%s: %s seed %llu, %.3f s, %llu events (%llu noise), %llu truth rows%s%s\n",
                 o.events_path.c_str(), o.scenario.c_str(), static_cast<unsigned long long>(o.seed),
                 static_cast<double>(r.duration_us) * 1e-6, static_cast<unsigned long long>(r.stats.events),
                 static_cast<unsigned long long>(r.stats.noise_events), static_cast<unsigned long long>(r.truth_rows),
                 o.truth_path.empty() ? "" : " -> ", o.truth_path.c_str());
  }
  return 0;
}

}  // namespace pltrack::cli
