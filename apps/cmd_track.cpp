// pltrack track: run the tracker over an event file.
#include <cstdio>
#include <fstream>
#include <sstream>

#include "apps/commands.hpp"
#include "apps/common.hpp"
#include "apps/progress.hpp"
#include "pipeline/params_json.hpp"
#include "pipeline/track_run.hpp"

namespace pltrack::cli {

Params take_params(Args& args) {
  // The preset first, then the file, then --set: each refines the one before.
  const std::optional<std::string> preset = args.value("--preset");
  std::optional<std::string> text;
  std::string source;
  if (auto file = args.value("--params")) {
    std::ifstream in(*file);
    if (!in) throw UsageError("cannot read --params file " + *file);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
    source = *file;
  }
  try {
    if (preset) (void)preset_params(*preset);  // a bad name is a usage error; a bad file is the file's own error
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  Params p = params_from(preset ? preset->c_str() : nullptr, text ? &*text : nullptr, source);
  for (const std::string& kv : args.values("--set")) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw UsageError("--set expects name=value, got \"" + kv + "\"");
    set_param(p, kv.substr(0, eq), kv.substr(eq + 1));
  }
  if (args.flag("--no-hibernation")) p.hibernation = false;
  p.validate();
  return p;
}

TrackOptions take_track_options(Args& args, bool resolve_auto) {
  TrackOptions o;
  o.reader = take_reader_options(args);
  o.reader.time_markers = args.flag("--time-markers");
  o.params = take_params(args);
  // auto (the default): the fastest backend this machine has; the outputs are the same.
  o.backend = args.value("--backend").value_or("auto");
  if (resolve_auto) o.backend = BackendFactory::resolve(o.backend);
  if (auto b = args.value("--batch")) {
    try {
      const long long n = std::stoll(*b);
      if (n < 1) throw UsageError("--batch must be >= 1");
      o.batch = static_cast<std::size_t>(n);
    } catch (const std::logic_error&) {
      throw UsageError("bad --batch \"" + *b + "\"");
    }
  }
  if (auto t = args.value("--threads")) {
    try {
      o.backend_options.threads = std::stoi(*t);
    } catch (const std::logic_error&) {
      throw UsageError("bad --threads \"" + *t + "\"");
    }
    if (o.backend_options.threads < 1) throw UsageError("--threads must be >= 1");
    if (BackendFactory::resolve(o.backend) != "tbb") throw UsageError("--threads applies to --backend tbb only");
  }
  if (auto d = args.value("--tbb-design")) {
    if (*d != "coarse" && *d != "medium" && *d != "fine") throw UsageError("--tbb-design must be coarse, medium or fine");
    if (BackendFactory::resolve(o.backend) != "tbb") throw UsageError("--tbb-design applies to --backend tbb only");
    o.backend_options.tbb_design = *d;
  }
  if (auto g = args.value("--tbb-guard")) {
    if (*g != "on" && *g != "off") throw UsageError("--tbb-guard must be on or off");
    if (BackendFactory::resolve(o.backend) != "tbb") throw UsageError("--tbb-guard applies to --backend tbb only");
    o.backend_options.tbb_guard = *g == "on";
  }
  if (auto d = args.value("--device")) {
    try {
      o.backend_options.device = std::stoi(*d);
    } catch (const std::logic_error&) {
      throw UsageError("bad --device \"" + *d + "\"");
    }
    if (o.backend_options.device < 0) throw UsageError("--device must be >= 0");
  }
  o.backend_options.kernels_dir = args.value("--kernels-dir").value_or("");
  if (auto m = args.value("--opencl-match-min")) {
    try {
      o.backend_options.opencl_match_min = std::stoll(*m);
    } catch (const std::logic_error&) {
      throw UsageError("bad --opencl-match-min \"" + *m + "\"");
    }
    if (o.backend_options.opencl_match_min < 0) throw UsageError("--opencl-match-min must be >= 0");
    if (BackendFactory::resolve(o.backend) != "opencl") throw UsageError("--opencl-match-min applies to --backend opencl only");
  }
  if (auto m = args.value("--opencl-filter-piece")) {
    long long n = 0;
    try {
      n = std::stoll(*m);
    } catch (const std::logic_error&) {
      throw UsageError("bad --opencl-filter-piece \"" + *m + "\"");
    }
    if (n < 1) throw UsageError("--opencl-filter-piece must be >= 1");
    if (BackendFactory::resolve(o.backend) != "opencl") throw UsageError("--opencl-filter-piece applies to --backend opencl only");
    o.backend_options.opencl_filter_piece = static_cast<std::size_t>(n);
  }
  if (auto m = args.value("--opencl-compute-units")) {
    try {
      o.backend_options.opencl_compute_units = std::stoi(*m);
    } catch (const std::logic_error&) {
      throw UsageError("bad --opencl-compute-units \"" + *m + "\"");
    }
    if (o.backend_options.opencl_compute_units < 1) throw UsageError("--opencl-compute-units must be >= 1");
    if (BackendFactory::resolve(o.backend) != "opencl") throw UsageError("--opencl-compute-units applies to --backend opencl only");
  }
  if (auto m = args.value("--opencl-read-ahead")) {
    try {
      o.backend_options.opencl_read_ahead = std::stoi(*m);
    } catch (const std::logic_error&) {
      throw UsageError("bad --opencl-read-ahead \"" + *m + "\"");
    }
    if (o.backend_options.opencl_read_ahead < 0) throw UsageError("--opencl-read-ahead must be >= 0");
    if (BackendFactory::resolve(o.backend) != "opencl") throw UsageError("--opencl-read-ahead applies to --backend opencl only");
  }
  if (auto m = args.value("--opencl-start")) {
    if (*m != "async" && *m != "wait") throw UsageError("--opencl-start must be async or wait, not \"" + *m + "\"");
    if (BackendFactory::resolve(o.backend) != "opencl") throw UsageError("--opencl-start applies to --backend opencl only");
    o.backend_options.opencl_async_start = *m == "async";
  }
  o.relative_time = args.flag("--relative-time");
  return o;
}

int cmd_track(Args& args) {
  TrackOptions o = take_track_options(args, true);
  o.tracks_path = args.value("--tracks").value_or("");
  o.labels_path = args.value("--labels").value_or("");
  o.summary_path = args.value("--summary").value_or("");
  o.max_lag_ms = take_number(args, "--max-lag-ms").value_or(0);
  o.stream_speed = take_number(args, "--stream-speed").value_or(1);
  if (!(o.max_lag_ms >= 0)) throw UsageError("--max-lag-ms must be >= 0");
  if (!(o.stream_speed > 0)) throw UsageError("--stream-speed must be > 0");
  const bool quiet = args.flag("--quiet");
  o.input = args.positionals(1, 1)[0];
  if (o.max_lag_ms > 0 && o.input != "-") {
    throw UsageError("--max-lag-ms applies to live input (FILE -) only: a file is never behind");
  }

  Progress progress(o.input, quiet);
  o.progress = [&](std::uint64_t events) { progress.update(events); };
  const TrackFigures f = run_track(o);
  progress.done();
  if (!quiet) {
    std::fprintf(stderr,
                 "%s: %llu events, %llu passed the filter, %llu lines with ID, lifetime mean %.3f s / median %.3f s; "
                 "%.3f s wall, %.0f events/s (%s backend)\n",
                 o.input.c_str(), static_cast<unsigned long long>(f.events),
                 static_cast<unsigned long long>(f.passed_filter), static_cast<unsigned long long>(f.lines_with_id),
                 f.mean_lifetime_s, f.median_lifetime_s, f.wall_s, f.events_per_s, o.backend.c_str());
    if (o.input == "-") {
      std::fprintf(stderr, "processing delay (chunk read -> its rows written) over %llu chunks: median %.3f ms, p99 %.3f ms\n",
                   static_cast<unsigned long long>(f.delay_chunks), f.delay_median_s * 1e3, f.delay_p99_s * 1e3);
    }
    if (o.max_lag_ms > 0) {
      std::fprintf(stderr, "overload: %llu events shed in %llu chunks (--max-lag-ms %g)\n",
                   static_cast<unsigned long long>(f.shed_events), static_cast<unsigned long long>(f.shed_batches),
                   o.max_lag_ms);
    }
    if (!f.backend_figures.empty())
      std::fprintf(stderr, "%s backend: %s\n", o.backend.c_str(), figures_text(f.backend_figures).c_str());
  }
  return 0;
}

int cmd_params(Args& args) {
  const Params p = take_params(args);
  args.positionals(0, 0);
  for (const ParamInfo& i : list_params(p)) {
    std::printf("%-26s %-10s %s%s%s%s\n", i.name.c_str(), i.value.c_str(), i.help.c_str(), i.range.empty() ? "" : " [",
                i.range.c_str(), i.range.empty() ? "" : "]");
  }
  return 0;
}

}  // namespace pltrack::cli
