// Throughput of both backends side by side: items/s = input events per
// second (whole tracker: filter, match, commit, ticks; no output files),
// for microbatch sizes from 256 to 1,000,000, on davis346_apriltag.txt and
// on a long simulated stream. For the opencl backend the time of one run is
// split into filter kernels, match kernels (delta launches among them),
// transfers (device times from profiling events), host commit and host time
// blocked on the device (steady_clock). At the end a table of the medians,
// with the opencl / reference ratio.
//
//   bench_backends [--long FILE]... [google-benchmark flags]
//   $PLTRACK_BENCH_LONG: a long stream (without any, powerline-flight, 10 s, is simulated)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>
#include <memory>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "reference/reference_backend.hpp"
#include "tracker/tracker.hpp"
#include "sim/sim_run.hpp"
#ifdef PLTRACK_HAVE_OPENCL
#include "host/opencl_backend.hpp"
#endif
#ifdef PLTRACK_HAVE_TBB
#include "tbb/tbb_backend.hpp"
#endif

namespace pltrack {
namespace {

const std::size_t kBatches[] = {256, 1024, 4096, 16384, 65536, 1000000};

struct Input {
  std::string name;
  bench::Recording rec;
};

// The input batches a reader would hand over (run_track reads
// max(batch, 65536) events at a time).
std::vector<EventBatch> split(const EventBatch& all, std::size_t batch) {
  const std::size_t read = std::max<std::size_t>(batch, 1 << 16);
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

struct Context {
  std::vector<Input> inputs;
#ifdef PLTRACK_HAVE_OPENCL
  std::shared_ptr<const opencl::Runtime> runtime;
#endif
  std::string device = "none";
};

void run_track(benchmark::State& state, const Context& ctx, const Input& in, const std::string& backend,
               std::size_t batch) {
  const Params params;
  (void)ctx;  // holds the OpenCL runtime where it is built in
  const std::vector<EventBatch> parts = split(in.rec.events, batch);
  double filter = 0, match = 0, delta = 0, transfer = 0, commit = 0, wait = 0;
  std::uint64_t ids = 0, confirmations = 0, new_objects = 0, delta_launches = 0;
  for (auto _ : state) {
    std::unique_ptr<Backend> be;
#ifdef PLTRACK_HAVE_OPENCL
    const opencl::OpenClBackend* ocl = nullptr;
    if (backend == "opencl") {
      auto b = std::make_unique<opencl::OpenClBackend>(ctx.runtime, in.rec.sensor, params);
      ocl = b.get();
      be = std::move(b);
    }
#endif
#ifdef PLTRACK_HAVE_TBB
    if (backend == "tbb") be = std::make_unique<TbbBackend>(in.rec.sensor, params);  // every hardware thread
#endif
    if (!be) be = std::make_unique<ReferenceBackend>(in.rec.sensor, params);
    Tracker t(in.rec.sensor, params, std::move(be), nullptr, batch);
    for (const EventBatch& p : parts) t.push(p);
    t.finish();
    ids = t.core().counts().ids_given;
#ifdef PLTRACK_HAVE_OPENCL
    if (ocl) {
      const opencl::OpenClTiming tm = ocl->timing();
      filter += tm.filter_kernel_s;
      match += tm.match_kernel_s;
      delta += tm.delta_kernel_s;
      transfer += tm.transfer_s;
      commit += tm.host_commit_s;
      wait += tm.host_wait_s;
      confirmations = ocl->counters().host_confirmations;
      new_objects = ocl->counters().host_tests_new_objects;
      delta_launches = ocl->counters().delta_launches;
    }
#endif
    benchmark::DoNotOptimize(ids);
  }
  const double n = static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * in.rec.events.size()));
  state.counters["ids"] = static_cast<double>(ids);
  if (backend == "opencl") {
    state.counters["filter_ms"] = 1e3 * filter / n;
    state.counters["match_ms"] = 1e3 * match / n;
    state.counters["delta_ms"] = 1e3 * delta / n;
    state.counters["transfer_ms"] = 1e3 * transfer / n;
    state.counters["commit_ms"] = 1e3 * commit / n;
    state.counters["wait_ms"] = 1e3 * wait / n;
    state.counters["host_confirmations"] = static_cast<double>(confirmations);
    state.counters["host_tests_new_objects"] = static_cast<double>(new_objects);
    state.counters["delta_launches"] = static_cast<double>(delta_launches);
  }
}

// Forwards to the console and keeps the medians for the final table.
class TableReporter : public benchmark::ConsoleReporter {
 public:
  TableReporter() : ConsoleReporter(OO_Tabular) {}  // no colour codes: the output goes to logs
  struct Row {
    double items_per_s = 0;
    std::map<std::string, double> counters;
  };
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.aggregate_name != "median") continue;
      Row row;
      for (const auto& [k, c] : r.counters) row.counters[k] = c.value;
      row.items_per_s = row.counters["items_per_second"];
      medians[r.run_name.function_name] = row;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, Row> medians;
};

std::string bench_name(const std::string& input, const std::string& backend, std::size_t batch) {
  return "track/" + input + "/" + backend + "/batch:" + std::to_string(batch);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown CPU";
}

}  // namespace
}  // namespace pltrack

int main(int argc, char** argv) {
  using namespace pltrack;
  std::vector<std::string> long_paths;
  if (const char* env = std::getenv("PLTRACK_BENCH_LONG"); env && *env) long_paths.push_back(env);
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::string(argv[i]) == "--long" && i + 1 < argc) {
      long_paths.push_back(argv[++i]);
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
#ifdef PLTRACK_HAVE_OPENCL
  ctx.runtime = opencl::make_runtime({});
  ctx.device = ctx.runtime->device_name();
#endif

  std::vector<std::string> backends = {"reference"};
#ifdef PLTRACK_HAVE_TBB
  backends.push_back("tbb");  // its rows are in the console output; bench_tbb has the thread scaling
#endif
#ifdef PLTRACK_HAVE_OPENCL
  backends.push_back("opencl");
#endif
  for (const Input& in : ctx.inputs) {
    for (const std::size_t batch : kBatches) {
      for (const std::string& be : backends) {
        benchmark::RegisterBenchmark(bench_name(in.name, be, batch).c_str(),
                                     [&ctx, &in, be, batch](benchmark::State& s) { run_track(s, ctx, in, be, batch); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->Iterations(1)
            ->Repetitions(5)
            ->ReportAggregatesOnly(true);
      }
    }
  }
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  std::printf("\nMedians of 5 runs; machine: %s, %u hardware threads; OpenCL device: %s\n", cpu_model().c_str(),
              std::thread::hardware_concurrency(), ctx.device.c_str());
  std::printf("opencl time split per run, ms: filter / match (delta) / transfer = device time; commit, wait = host time\n\n");
  std::printf("| input | events | batch | reference ev/s | opencl ev/s | opencl/ref | filter | match (delta) | transfer | commit | wait | delta launches | host conf. | host new |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Input& in : ctx.inputs) {
    for (const std::size_t batch : kBatches) {
      const auto r = reporter.medians.find(bench_name(in.name, "reference", batch));
      const auto o = reporter.medians.find(bench_name(in.name, "opencl", batch));
      if (r == reporter.medians.end()) continue;
      std::printf("| %s | %zu | %zu | %.0f |", in.name.c_str(), in.rec.events.size(), batch, r->second.items_per_s);
      if (o == reporter.medians.end()) {
        std::printf(" - | - | - | - | - | - | - | - | - | - |\n");
        continue;
      }
      auto c = [&](const char* k) { return o->second.counters[k]; };
      std::printf(" %.0f | %.2f | %.1f | %.1f (%.1f) | %.1f | %.1f | %.1f | %.0f | %.0f | %.0f |\n", o->second.items_per_s,
                  o->second.items_per_s / r->second.items_per_s, c("filter_ms"), c("match_ms"), c("delta_ms"),
                  c("transfer_ms"), c("commit_ms"), c("wait_ms"), c("delta_launches"), c("host_confirmations"),
                  c("host_tests_new_objects"));
    }
  }
  benchmark::Shutdown();
  return 0;
}
