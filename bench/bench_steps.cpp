// The tracker's steps one by one (items = events, so the output is events/s),
// under names that stay comparable over time:
//   BM_Filter/<input>            the §3 filter alone
//   BM_LineAddition/<n>          one event on one of n lines: match (§4) and join
//   BM_ClusterAddition/<n>       one event on one of n clusters: match (§5) and join
//   BM_ClusterCreation           events that grow chains into new clusters (§6)
//   BM_Check/<lines>             one periodic check (§8) with that many lines
//   BM_Track/<backend>/<input>   end to end, in memory, no outputs
// The *Scan variants run match_event (every object tested) for comparison
// with the index the reference backend uses.
//
//   bench_steps [google-benchmark flags]
//   $PLTRACK_BENCH_FLIGHT: a simulated flight (.bin); without it powerline-flight,
//   6 s, seed 1, is simulated into the temp folder once.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "pipeline/backends.hpp"
#include "reference/match_index.hpp"
#include "reference/reference_backend.hpp"
#include "sim/sim_run.hpp"
#include "tests/tracker/support.hpp"  // TrackerCoreTestAccess: hand-made states with n objects
#include "tracker/sae_filter.hpp"
#include "tracker/tracker.hpp"

namespace pltrack {
namespace {

using Access = TrackerCoreTestAccess;
constexpr SensorSize kSensor{346, 260};

const bench::Recording& apriltag() {
  static const bench::Recording r = bench::load(bench::data_file("davis346_apriltag.txt"));
  return r;
}

const bench::Recording& flight() {
  static const bench::Recording r = [] {
    std::string path;
    if (const char* env = std::getenv("PLTRACK_BENCH_FLIGHT"); env && *env) {
      path = env;
    } else {
      path = (std::filesystem::temp_directory_path() / "pltrack-bench-powerline-flight-6s-seed1.bin").string();
      if (!std::filesystem::exists(path)) {
        sim::SimRunOptions so;
        so.scenario = "powerline-flight";
        so.seed = 1;
        so.duration_s = 6.0;
        // Written under a temporary name first (another benchmark process may
        // read `path`); the name keeps the .bin ending that picks the format.
        so.events_path = path + ".part.bin";
        sim::simulate_files(so);
        std::filesystem::rename(so.events_path, path);
      }
    }
    return bench::load(path);
  }();
  return r;
}

const bench::Recording* input(const std::string& name) {
  const bench::Recording& r = name == "apriltag" ? apriltag() : flight();
  return r.ok ? &r : nullptr;
}

void BM_Filter(benchmark::State& state, const std::string& name) {
  const bench::Recording* rec = input(name);
  if (!rec) return state.SkipWithError("input not found (set PLTRACK_DATA_DIR)");
  const Params params;
  std::vector<Event> events;
  events.reserve(rec->events.size());
  for (std::size_t i = 0; i < rec->events.size(); ++i) events.push_back(rec->events[i]);
  std::size_t passed = 0;
  for (auto _ : state) {
    SaeFilter f(rec->sensor, params);
    passed = 0;
    for (const Event& e : events) passed += f.process(e);
    benchmark::DoNotOptimize(passed);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * events.size()));
  state.counters["pass"] = static_cast<double>(passed) / static_cast<double>(events.size());
}

// Short stationary objects on an 8 x 8 grid over the sensor, far enough
// apart that an event near one matches only that one (beyond 64, further
// layers shifted by 5 px: parallel, but too far apart to merge).
Point2 slot(int i) { return {21.0 + 43.0 * (i % 8) + 5.0 * (i / 64), 16.0 + 32.0 * (i / 8 % 8)}; }

std::vector<PointEvent> vertical_points(Point2 c, int half, Micros t) {
  std::vector<PointEvent> pts;
  for (int dy = -half; dy <= half; ++dy) {
    pts.push_back({t + dy + half, static_cast<std::int16_t>(c.x), static_cast<std::int16_t>(c.y + dy)});
  }
  return pts;
}

// A core anchored at 0 (next tick at 5 ms) holding n active lines.
std::unique_ptr<TrackerCore> core_with_lines(int n, int half_length) {
  auto core = std::make_unique<TrackerCore>(kSensor, Params{}, nullptr);
  core->advance_to(0);
  for (int i = 0; i < n; ++i) {
    std::vector<PointEvent> pts = vertical_points(slot(i), half_length, 0);
    const std::vector<PointEvent> more = vertical_points(slot(i), half_length, 100);  // spread in t: a plane
    pts.insert(pts.end(), more.begin(), more.end());
    Access::add_line(*core, pts, LineState::Active, 0, i);
  }
  return core;
}

std::unique_ptr<TrackerCore> core_with_clusters(int n) {
  auto core = std::make_unique<TrackerCore>(kSensor, Params{}, nullptr);
  core->advance_to(0);
  for (int i = 0; i < n; ++i) Access::add_cluster(*core, vertical_points(slot(i), 5, 0));
  return core;
}

// Events on the objects in turn, within +-4 px of the centres, at times
// inside the first tick interval (no tick runs).
std::vector<Event> events_on(int n) {
  std::vector<Event> ev;
  for (int k = 0; k < 4096; ++k) {
    const Point2 c = slot(k % n);
    ev.push_back({1000 + k % 3000, static_cast<std::uint16_t>(c.x), static_cast<std::uint16_t>(c.y + (k / n) % 9 - 4), 1});
  }
  return ev;
}

template <class MakeCore>
void addition(benchmark::State& state, MakeCore make_core, bool scan) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<Event> ev = events_on(n);
  std::unique_ptr<TrackerCore> core = make_core(n);
  MatchIndex index(kSensor);
  std::vector<int> matches;
  std::size_t k = 0, since_reset = 0;
  for (auto _ : state) {
    const Event& e = ev[k];
    core->commit_filtered(e, scan ? match_event(*core, e, matches) : index.match(*core, e, matches));
    if (++k == ev.size()) k = 0;
    if (++since_reset == 1 << 16) {  // objects grow with every join: start again now and then
      state.PauseTiming();
      core = make_core(n);
      since_reset = 0;
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["objects"] = n;
}

void BM_LineAddition(benchmark::State& s) { addition(s, [](int n) { return core_with_lines(n, 10); }, false); }
void BM_LineAdditionScan(benchmark::State& s) { addition(s, [](int n) { return core_with_lines(n, 10); }, true); }
void BM_ClusterAddition(benchmark::State& s) { addition(s, core_with_clusters, false); }
void BM_ClusterAdditionScan(benchmark::State& s) { addition(s, core_with_clusters, true); }
BENCHMARK(BM_LineAddition)->RangeMultiplier(2)->Range(1, 64);
BENCHMARK(BM_LineAdditionScan)->RangeMultiplier(2)->Range(1, 64);
BENCHMARK(BM_ClusterAddition)->RangeMultiplier(2)->Range(1, 64);
BENCHMARK(BM_ClusterAdditionScan)->RangeMultiplier(2)->Range(1, 64);

// Straight 7-pixel segments drawn pixel by pixel at distinct places: six
// events wait on the unassigned surface, the seventh's chain becomes a cluster.
void BM_ClusterCreation(benchmark::State& state) {
  std::vector<Event> ev;
  for (int row = 0; row < 64; ++row) {
    for (int seg = 0; seg < 30; ++seg) {
      for (int j = 0; j < 7; ++j) {
        ev.push_back({static_cast<Micros>(ev.size()), static_cast<std::uint16_t>(4 + seg * 11 + j),
                      static_cast<std::uint16_t>(2 + row * 4), 1});
      }
    }
  }
  std::vector<int> matches;
  std::uint64_t created = 0;
  for (auto _ : state) {
    TrackerCore core(kSensor, Params{}, nullptr);
    core.advance_to(0);
    MatchIndex index(kSensor);
    for (const Event& e : ev) {
      core.advance_to(e.t);
      core.commit_filtered(e, index.match(core, e, matches));
    }
    created = core.counts().clusters_created;
    benchmark::DoNotOptimize(created);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * ev.size()));
  state.counters["clusters"] = static_cast<double>(created);
}
BENCHMARK(BM_ClusterCreation)->Unit(benchmark::kMicrosecond);

// One check tick (at 20 ms) over n active lines of 240 events each.
void BM_Check(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  auto prepared = std::make_unique<TrackerCore>(kSensor, Params{}, nullptr);
  prepared->advance_to(0);
  for (int i = 0; i < n; ++i) {
    std::vector<PointEvent> pts;
    for (int r = 0; r < 10; ++r) {
      const std::vector<PointEvent> part = vertical_points(slot(i), 12, r * 1500);
      pts.insert(pts.end(), part.begin(), part.end());
    }
    Access::add_line(*prepared, pts, LineState::Active, 0, i);
  }
  prepared->advance_to(19'999);  // the refresh ticks at 5, 10, 15 ms
  std::uint64_t events = 0;
  for (const Line& l : prepared->lines()) events += l.events.size();
  for (auto _ : state) {
    state.PauseTiming();
    TrackerCore core = *prepared;
    state.ResumeTiming();
    core.advance_to(20'000);
    benchmark::DoNotOptimize(core.lines().data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * events));
  state.counters["lines"] = n;
}
BENCHMARK(BM_Check)->RangeMultiplier(4)->Range(1, 256)->Unit(benchmark::kMicrosecond);

void BM_Track(benchmark::State& state, const std::string& backend, const std::string& name) {
  const bench::Recording* rec = input(name);
  if (!rec) return state.SkipWithError("input not found (set PLTRACK_DATA_DIR)");
  const Params params;
  static BackendFactory factory;  // keeps the OpenCL runtime (compiled kernels) across runs
  std::uint64_t ids = 0;
  for (auto _ : state) {
    Tracker t(rec->sensor, params, factory.make(backend, rec->sensor, params), nullptr);
    t.push(rec->events);
    t.finish();
    ids = t.core().counts().ids_given;
    benchmark::DoNotOptimize(ids);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rec->events.size()));
  state.counters["ids"] = static_cast<double>(ids);
}

}  // namespace
}  // namespace pltrack

int main(int argc, char** argv) {
  using namespace pltrack;
  for (const char* in : {"apriltag", "flight"}) {
    benchmark::RegisterBenchmark((std::string("BM_Filter/") + in).c_str(), BM_Filter, std::string(in))
        ->Unit(benchmark::kMillisecond);
  }
  std::vector<std::string> backends = {"reference"};
#ifdef PLTRACK_HAVE_OPENCL
  backends.push_back("opencl");
#endif
  for (const std::string& be : backends) {
    for (const char* in : {"apriltag", "flight"}) {
      benchmark::RegisterBenchmark(("BM_Track/" + be + "/" + in).c_str(), BM_Track, be, std::string(in))
          ->Unit(benchmark::kMillisecond)
          ->MeasureProcessCPUTime();  // the opencl backend's device threads (PoCL) count too
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
