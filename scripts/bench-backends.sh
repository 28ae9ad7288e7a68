#!/usr/bin/env bash
# Throughput of the reference and opencl backends side by side (events/s,
# median of 5 runs, batch sizes 256 .. 1,000,000) on davis346_apriltag.txt and
# long simulated streams, with the opencl time split. Prints Markdown tables
# at the end (the medians with ratios to the reference; the crossover of host
# and kernel matching per microbatch size); the raw Google Benchmark JSON goes
# to build-bench/bench_backends.json.
#
#   scripts/bench-backends.sh [--long FILE.bin]... [--build DIR] [--batches N,N,...] [--before]
#                             [--filter REGEX] [--interleave] [--compute-units N]
#   default long streams: pltrack simulate powerline-flight --duration 20 and
#   dense-64 --duration 5 (seed 1); --before adds the opencl design before
#   issue 10 (opencl-before); --filter: Google Benchmark's --benchmark_filter;
#   --interleave: the repetitions of all benchmarks in random order (on a
#   shared machine both backends then see the same load); --compute-units N:
#   the opencl variants on a sub-device of N compute units
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-bench
longs=()
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --long) longs+=(--long "$2"); shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --batches) extra+=(--batches "$2"); shift 2 ;;
    --before) extra+=(--before); shift ;;
    --filter) extra+=(--benchmark_filter="$2"); shift 2 ;;
    --interleave) extra+=(--benchmark_enable_random_interleaving=true); shift ;;
    --compute-units) extra+=(--compute-units "$2"); shift 2 ;;
    *) echo "usage: scripts/bench-backends.sh [--long FILE.bin] [--build DIR] [--batches N,N,...] [--before] [--filter REGEX] [--interleave] [--compute-units N]" >&2
       exit 2 ;;
  esac
done
if [ -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" >/dev/null  # an existing build keeps its options
else
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DPLTRACK_BUILD_TESTS=OFF >/dev/null
fi
cmake --build "$build" -j "$(nproc)" --target pltrack bench_backends >/dev/null
if [ ${#longs[@]} -eq 0 ]; then
  for spec in powerline-flight:20 dense-64:5; do
    name=${spec%%:*} secs=${spec##*:}
    f="$build/$name-${secs}s.bin"
    [ -f "$f" ] || "$build/pltrack" simulate "$name" --seed 1 --duration "$secs" --out "$f" >/dev/null
    longs+=(--long "$f")
  done
fi
"$build/pltrack" devices || true
echo "machine: $(nproc) hardware threads, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "load before the run: $(cut -d' ' -f1-3 /proc/loadavg)"
"$build/bench/bench_backends" "${longs[@]}" "${extra[@]}" --benchmark_color=false \
  --benchmark_out="$build/bench_backends.json" --benchmark_out_format=json
