// Throughput of the reference backend (single-threaded, the oracle):
// items/s = input events per second, outputs not written.
#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "reference/reference_backend.hpp"
#include "tracker/sae_filter.hpp"
#include "tracker/tracker.hpp"

namespace pltrack {
namespace {

const bench::Recording& apriltag() {
  static const bench::Recording r = bench::load(bench::data_file("davis346_apriltag.txt"));
  return r;
}

void BM_ReferenceTrackAprilTag(benchmark::State& state) {
  const auto& rec = apriltag();
  if (!rec.ok) {
    state.SkipWithError("davis346_apriltag.txt not found (set PLTRACK_DATA_DIR)");
    return;
  }
  const Params params;
  std::uint64_t ids = 0;
  for (auto _ : state) {
    Tracker t(rec.sensor, params, std::make_unique<ReferenceBackend>(rec.sensor, params), nullptr);
    t.push(rec.events);
    t.finish();
    ids = t.core().counts().ids_given;
    benchmark::DoNotOptimize(ids);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rec.events.size()));
  state.counters["ids"] = static_cast<double>(ids);
}
BENCHMARK(BM_ReferenceTrackAprilTag)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReferenceFilterAprilTag(benchmark::State& state) {
  const auto& rec = apriltag();
  if (!rec.ok) {
    state.SkipWithError("davis346_apriltag.txt not found (set PLTRACK_DATA_DIR)");
    return;
  }
  const Params params;
  for (auto _ : state) {
    SaeFilter f(rec.sensor, params);
    std::size_t passed = 0;
    for (std::size_t i = 0; i < rec.events.size(); ++i) passed += f.process(rec.events[i]);
    benchmark::DoNotOptimize(passed);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rec.events.size()));
}
BENCHMARK(BM_ReferenceFilterAprilTag)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace pltrack

BENCHMARK_MAIN();
