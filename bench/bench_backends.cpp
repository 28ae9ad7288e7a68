// Throughput of the backends side by side: items/s = input events per
// second (whole tracker: filter, match, commit, ticks; no output files),
// for microbatch sizes from 256 to 1,000,000, on davis346_apriltag.txt and
// on a long simulated stream. Backends: reference, opencl (its defaults for
// the device), opencl-kernel (every microbatch by the match kernel) and,
// with --before, opencl-before (the design before issue 10: per-event
// filter kernels over the whole read chunk, every microbatch by the kernel).
// For the opencl variants the time of one run is split into filter kernels,
// match kernels (delta launches among them), transfers (device times from
// profiling events), host commit and host time blocked on the device
// (steady_clock). At the end a table of the medians, with the ratios to the
// reference, and the crossover table: wall time per microbatch by number of
// filtered events, host-matched (opencl on a CPU device) vs kernel-matched
// (opencl-kernel), summed over all runs.
//
//   bench_backends [--long FILE]... [--batches N,N,...] [--before] [--repetitions N] [google-benchmark flags]
//   --repetitions N: runs per benchmark (default 5), the median reported
//   $PLTRACK_BENCH_LONG: a long stream (without any, powerline-flight, 10 s, is simulated)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <thread>
#include <variant>
#include <string>
#include <vector>

#include "bench_report.hpp"
#include "bench_support.hpp"
#include "core/batching.hpp"
#ifdef PLTRACK_HAVE_OPENCL
#include "host/opencl_backend.hpp"
#endif
#include "pipeline/backends.hpp"
#include "sim/sim_run.hpp"
#include "tracker/tracker.hpp"

namespace pltrack {
namespace {

const std::vector<std::size_t> kBatches = {256, 1024, 4096, 16384, 65536, 1000000};

// A backend as the benchmark names it, and the factory options that make it.
struct Variant {
  std::string name;     // in the benchmark's name
  std::string backend;  // BackendFactory name
  BackendOptions options;
};

struct Input {
  std::string name;
  bench::Recording rec;
};

// The input batches a reader would hand over (run_track's read chunk).
std::vector<EventBatch> split(const EventBatch& all, std::size_t batch) {
  const std::size_t read = read_chunk_for(batch);
  std::vector<EventBatch> out;
  for (std::size_t b = 0; b < all.size(); b += read) {
    EventBatch part;
    const std::size_t e = std::min(all.size(), b + read);
    part.t.assign(all.t.begin() + static_cast<long>(b), all.t.begin() + static_cast<long>(e));
    part.x.assign(all.x.begin() + static_cast<long>(b), all.x.begin() + static_cast<long>(e));
    part.y.assign(all.y.begin() + static_cast<long>(b), all.y.begin() + static_cast<long>(e));
    part.p.assign(all.p.begin() + static_cast<long>(b), all.p.begin() + static_cast<long>(e));
    out.push_back(std::move(part));
  }
  return out;
}

// A backend figure by name, as a number (0 where the backend has none).
double figure(const std::vector<BackendFigure>& figures, const std::string& name) {
  for (const BackendFigure& f : figures) {
    if (f.name != name) continue;
    if (const auto* d = std::get_if<double>(&f.value)) return *d;
    if (const auto* u = std::get_if<std::uint64_t>(&f.value)) return static_cast<double>(*u);
    if (const auto* i = std::get_if<std::int64_t>(&f.value)) return static_cast<double>(*i);
  }
  return 0;
}

// Microbatch costs summed over runs, per input, batch and variant.
struct CostSum {
  static constexpr int kBuckets = 24;
  double seconds[kBuckets] = {};
  double microbatches[kBuckets] = {};
  double events[kBuckets] = {};
};

struct Context {
  std::vector<Input> inputs;
  std::vector<Variant> variants;
  std::map<std::string, std::unique_ptr<BackendFactory>> factories;  // per variant: keep the OpenCL runtime
  std::string device = "none";
  std::map<std::string, CostSum> costs;  // key: input/variant/batch
};

void add_costs(Context& ctx, const std::string& key, const Backend& b) {
#ifdef PLTRACK_HAVE_OPENCL
  const auto* o = dynamic_cast<const opencl::OpenClBackend*>(&b);
  if (!o) return;
  const opencl::MicrobatchCosts& m = o->microbatch_costs();
  static_assert(opencl::MicrobatchCosts::kBuckets == CostSum::kBuckets);
  CostSum& c = ctx.costs[key];
  const int path = o->match_min_events() == 0 ? 1 : 0;  // opencl-kernel: kernel-matched; else host-matched
  for (int q = 0; q < CostSum::kBuckets; ++q) {
    c.seconds[q] += m.seconds[path][q];
    c.microbatches[q] += static_cast<double>(m.microbatches[path][q]);
    c.events[q] += static_cast<double>(m.events[path][q]);
  }
#else
  (void)ctx, (void)key, (void)b;
#endif
}

void run_track(benchmark::State& state, Context& ctx, const Input& in, const Variant& variant, std::size_t batch) {
  const Params params;
  const std::vector<EventBatch> parts = split(in.rec.events, batch);
  double filter = 0, match = 0, delta = 0, transfer = 0, commit = 0, wait = 0;
  double confirmations = 0, new_objects = 0, delta_launches = 0;
  std::uint64_t ids = 0;
  BackendFactory& factory = *ctx.factories.at(variant.name);
  for (auto _ : state) {
    Tracker t(in.rec.sensor, params, factory.make(variant.backend, in.rec.sensor, params), nullptr, batch);
    for (const EventBatch& p : parts) t.push(p);
    t.finish();
    ids = t.core().counts().ids_given;
    add_costs(ctx, in.name + "/" + variant.name + "/" + std::to_string(batch), t.backend());
    const std::vector<BackendFigure> f = t.backend().figures();
    filter += figure(f, "time_filter_kernel_s");
    match += figure(f, "time_match_kernel_s");
    delta += figure(f, "time_delta_kernel_s");
    transfer += figure(f, "time_transfer_s");
    commit += figure(f, "time_host_commit_s") + figure(f, "time_host_match_s");
    wait += figure(f, "time_host_wait_s");
    confirmations = figure(f, "host_confirmations");
    new_objects = figure(f, "host_tests_new_objects");
    delta_launches = figure(f, "delta_launches");
    benchmark::DoNotOptimize(ids);
  }
  const double n = static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * in.rec.events.size()));
  state.counters["ids"] = static_cast<double>(ids);
  if (variant.backend == "opencl") {
    state.counters["filter_ms"] = 1e3 * filter / n;
    state.counters["match_ms"] = 1e3 * match / n;
    state.counters["delta_ms"] = 1e3 * delta / n;
    state.counters["transfer_ms"] = 1e3 * transfer / n;
    state.counters["commit_ms"] = 1e3 * commit / n;
    state.counters["wait_ms"] = 1e3 * wait / n;
    state.counters["host_confirmations"] = confirmations;
    state.counters["host_tests_new_objects"] = new_objects;
    state.counters["delta_launches"] = delta_launches;
  }
}

std::string bench_name(const std::string& input, const std::string& variant, std::size_t batch) {
  return "track/" + input + "/" + variant + "/batch:" + std::to_string(batch);
}

}  // namespace
}  // namespace pltrack

int main(int argc, char** argv) {
  using namespace pltrack;
  std::vector<std::string> long_paths;
  std::vector<std::size_t> batches = kBatches;
  bool before = false;
  int compute_units = 0;  // opencl variants: a sub-device of N compute units (0: the default)
  int repetitions = 5;
  if (const char* env = std::getenv("PLTRACK_BENCH_LONG"); env && *env) long_paths.push_back(env);
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--long" && i + 1 < argc) {
      long_paths.push_back(argv[++i]);
      continue;
    }
    if (a == "--batches" && i + 1 < argc) {
      batches.clear();
      std::string list = argv[++i];
      for (std::size_t p = 0; p < list.size();) {
        const std::size_t c = std::min(list.find(',', p), list.size());
        batches.push_back(static_cast<std::size_t>(std::stoull(list.substr(p, c - p))));
        p = c + 1;
      }
      continue;
    }
    if (a == "--before") {
      before = true;
      continue;
    }
    if (a == "--compute-units" && i + 1 < argc) {
      compute_units = std::stoi(argv[++i]);
      continue;
    }
    if (a == "--repetitions" && i + 1 < argc) {
      repetitions = std::max(1, std::stoi(argv[++i]));
      continue;
    }
    args.push_back(argv[i]);
  }
  int n_args = static_cast<int>(args.size());
  benchmark::Initialize(&n_args, args.data());

  Context ctx;
  {
    Input a{"apriltag", bench::load(bench::data_file("davis346_apriltag.txt"))};
    if (a.rec.ok) ctx.inputs.push_back(std::move(a));
    else std::fprintf(stderr, "davis346_apriltag.txt not found (set PLTRACK_DATA_DIR): skipped\n");
  }
  if (long_paths.empty()) {
    const std::string path = (std::filesystem::temp_directory_path() / "powerline-flight-10s.bin").string();
    if (!std::filesystem::exists(path)) {
      sim::SimRunOptions so;
      so.scenario = "powerline-flight";
      so.seed = 1;
      so.duration_s = 10.0;
      so.events_path = path;
      sim::simulate_files(so);
    }
    long_paths.push_back(path);
  }
  for (const std::string& path : long_paths) {
    Input in{std::filesystem::path(path).stem().string(), bench::load(path)};
    if (!in.rec.ok) {
      std::fprintf(stderr, "%s not found\n", path.c_str());
      return 2;
    }
    ctx.inputs.push_back(std::move(in));
  }
  for (const std::string& be : BackendFactory::available()) {
    BackendOptions plain;
    plain.opencl_async_start = false;  // in memory: the device path itself, every repetition
    if (be == "opencl") plain.opencl_compute_units = compute_units;
    ctx.variants.push_back({be, be, plain});
    if (be != "opencl") continue;
    BackendOptions kernel = plain;
    kernel.opencl_match_min = 0;
    ctx.variants.push_back({"opencl-kernel", be, kernel});
    if (before) {
      BackendOptions old = kernel;
      old.opencl_filter_kernels = 0;  // per event
      old.opencl_filter_piece = static_cast<std::size_t>(-1);
      ctx.variants.push_back({"opencl-before", be, old});
    }
  }
  for (const Variant& v : ctx.variants) ctx.factories[v.name] = std::make_unique<BackendFactory>(v.options);
  if (!ctx.inputs.empty()) {
    for (const Variant& v : ctx.variants) {
      // The OpenCL device's name, from a backend made once up front (it also builds the kernels).
      const auto b = ctx.factories.at(v.name)->make(v.backend, ctx.inputs.front().rec.sensor, Params{});
      for (const BackendFigure& f : b->figures()) {
        if (f.name == "opencl_device") ctx.device = std::get<std::string>(f.value);
      }
    }
  }
  for (const Input& in : ctx.inputs) {
    for (const std::size_t batch : batches) {
      for (const Variant& v : ctx.variants) {
        benchmark::RegisterBenchmark(bench_name(in.name, v.name, batch).c_str(),
                                     [&ctx, &in, &v, batch](benchmark::State& s) { run_track(s, ctx, in, v, batch); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->Iterations(1)
            ->Repetitions(repetitions)
            ->ReportAggregatesOnly(true);
      }
    }
  }
  bench::TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  std::printf("\nMedians of %d runs; machine: %s, %u hardware threads; OpenCL device: %s\n", repetitions,
              bench::cpu_model().c_str(), std::thread::hardware_concurrency(), ctx.device.c_str());
  std::printf("opencl (its defaults) time split per run, ms: filter / match (delta) / transfer = device time; commit "
              "(host matching included), wait = host time\n\n");
  std::printf("| input | events | batch | reference ev/s | opencl ev/s | opencl/ref | opencl-kernel/ref |%s filter | "
              "match (delta) | transfer | commit | wait | delta launches | host conf. | host new |\n",
              before ? " opencl-before/ref |" : "");
  std::printf("|---|---:|---:|---:|---:|---:|---:|%s---:|---:|---:|---:|---:|---:|---:|---:|\n", before ? "---:|" : "");
  auto ratio = [&](const std::string& input, const std::string& variant, std::size_t batch, double ref) -> std::string {
    const auto it = reporter.medians.find(bench_name(input, variant, batch));
    if (it == reporter.medians.end() || ref <= 0) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", it->second.items_per_s / ref);
    return buf;
  };
  for (const Input& in : ctx.inputs) {
    for (const std::size_t batch : batches) {
      const auto r = reporter.medians.find(bench_name(in.name, "reference", batch));
      const auto o = reporter.medians.find(bench_name(in.name, "opencl", batch));
      if (r == reporter.medians.end()) continue;
      std::printf("| %s | %zu | %zu | %.0f |", in.name.c_str(), in.rec.events.size(), batch, r->second.items_per_s);
      if (o == reporter.medians.end()) {
        std::printf(" - | - | - |%s - | - | - | - | - | - | - | - | - |\n", before ? " - |" : "");
        continue;
      }
      const double ref = r->second.items_per_s;
      auto c = [&](const char* k) { return o->second.counters[k]; };
      std::printf(" %.0f | %.2f | %s |", o->second.items_per_s, o->second.items_per_s / ref,
                  ratio(in.name, "opencl-kernel", batch, ref).c_str());
      if (before) std::printf(" %s |", ratio(in.name, "opencl-before", batch, ref).c_str());
      std::printf(" %.1f | %.1f (%.1f) | %.1f | %.1f | %.1f | %.0f | %.0f | %.0f |\n", c("filter_ms"), c("match_ms"),
                  c("delta_ms"), c("transfer_ms"), c("commit_ms"), c("wait_ms"), c("delta_launches"),
                  c("host_confirmations"), c("host_tests_new_objects"));
    }
  }
  // The crossover: per microbatch, host matching (opencl) against the match
  // kernel (opencl-kernel), by filtered events in the microbatch.
  for (const Input& in : ctx.inputs) {
    for (const std::size_t batch : batches) {
      const auto h = ctx.costs.find(in.name + "/opencl/" + std::to_string(batch));
      const auto k = ctx.costs.find(in.name + "/opencl-kernel/" + std::to_string(batch));
      if (h == ctx.costs.end() || k == ctx.costs.end()) continue;
      std::printf("\n%s, batch %zu: wall time per microbatch (filter wait excluded, commit included), all runs\n\n",
                  in.name.c_str(), batch);
      std::printf("| filtered events | microbatches | host us | kernel us | kernel/host |\n|---|---:|---:|---:|---:|\n");
      for (int q = 0; q < CostSum::kBuckets; ++q) {
        const double hm = h->second.microbatches[q], km = k->second.microbatches[q];
        if (hm == 0 || km == 0) continue;
        const double hu = 1e6 * h->second.seconds[q] / hm, ku = 1e6 * k->second.seconds[q] / km;
        std::printf("| %llu-%llu | %.0f | %.1f | %.1f | %.2f |\n", 1ull << q, (2ull << q) - 1, hm, hu, ku, ku / hu);
      }
    }
  }
  benchmark::Shutdown();
  return 0;
}
