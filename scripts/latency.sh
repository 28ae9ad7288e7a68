#!/usr/bin/env bash
# Live latency (issue "Live in the loop"): the simulated 60 s flight and
# dense-64 replayed at 10 k, 100 k, 1 M and 5 M events/s into
# `pltrack track - --tracks -`, every backend built in; per tick, the delay
# from the stream passing the tick's time to the tick's first row on the
# tracker's standard output (bench/latency.cpp): median, p99, max, and the
# tracker's CPU load. Writes the table into docs/performance.md (between
# its latency markers; scripts/bench.sh keeps that block) and prints it.
#
#   scripts/latency.sh [--build DIR] [--out FILE] [--rates "10000 ..."] [--backends "reference ..."]
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-bench out=docs/performance.md rates="10000 100000 1000000 5000000" backends=""
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --rates) rates="$2"; shift 2 ;;
    --backends) backends="$2"; shift 2 ;;
    *) echo "usage: scripts/latency.sh [--build DIR] [--out FILE] [--rates \"R ...\"] [--backends \"B ...\"]" >&2; exit 2 ;;
  esac
done
if [ -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" >/dev/null
else
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DPLTRACK_BUILD_TESTS=OFF >/dev/null
fi
cmake --build "$build" -j "$(nproc)" --target pltrack bench_latency core_latency >/dev/null
pl="$build/pltrack"
work="$build/bench-data"
mkdir -p "$work"
flight="$work/flight-60s.bin" dense="$work/dense-64-20s.bin"
[ -f "$flight" ] || "$pl" simulate powerline-flight --seed 1 --duration 60 --out "$flight" --quiet
[ -f "$dense" ] || "$pl" simulate dense-64 --seed 1 --duration 20 --out "$dense" --quiet
if [ -z "$backends" ]; then
  backends="reference"
  "$pl" track "$flight" --backend tbb --quiet --summary /dev/null >/dev/null 2>&1 && backends="$backends tbb"
  "$pl" devices >/dev/null 2>&1 && backends="$backends opencl"
fi
# Enough wall time at each rate for about a hundred ticks with rows.
wall_for() {
  case "$1" in
    10000) echo 30 ;;
    100000) echo 10 ;;
    *) echo 5 ;;
  esac
}
rt_before=$("$build/bench/core_latency" --max-pairs 1 | awk '{print $3}')
rows=()
for in in "$flight" "$dense"; do
  for rate in $rates; do
    for be in $backends; do
      line=$("$build/bench/bench_latency" "$pl" "$in" "$rate" "$be" --wall "$(wall_for "$rate")")
      echo "latency.sh: $line" >&2
      rows+=("$line")
    done
  done
done
# Overload: a gen4 scene (1280x720, 256 lines, 24 M events/s) at three
# times what the tracker can do, with --max-lag-ms 50, for 10 s and 60 s.
# The robust preset (about 4 M events/s here): three times the paper
# preset's rate is more than the replay itself can write on 2 cores.
gen4="$work/gen4-0.5s.bin"
[ -f "$gen4" ] || "$pl" simulate dense-64 --seed 1 --duration 0.5 --sensor 1280x720 --set lines=256 \
  --set speed_px_s=200 --set length_min_px=150 --set length_max_px=400 --set noise_rate=1 --out "$gen4" --quiet
g_events=$("$pl" info "$gen4" | sed -E 's/.*"events": ([0-9]+).*/\1/')
g_wall=$( { /usr/bin/time -f %e "$pl" track "$gen4" --preset robust --quiet --summary /dev/null; } 2>&1 | tail -1)
capacity=$(awk -v e="$g_events" -v w="$g_wall" 'BEGIN {printf "%.0f", e / w}')
over_rate=$((3 * capacity))
over_speed=$(awk -v r="$over_rate" -v e="$g_events" 'BEGIN {printf "%.6f", r / (e / 0.5)}')
over=()
for wall in 10 60; do
  line=$("$build/bench/bench_latency" "$pl" "$gen4" "$over_rate" reference --wall "$wall" --from 0 -- \
    --preset robust --max-lag-ms 50 --stream-speed "$over_speed")
  echo "latency.sh: overload $wall s: $line" >&2
  over+=("$wall $line")
done
rt_after=$("$build/bench/core_latency" --max-pairs 1 | awk '{print $3}')
table=$(
  echo "<!-- latency:begin (scripts/latency.sh) -->"
  echo "## Live latency (\`scripts/latency.sh\`)"
  echo
  echo "A recording replayed at a fixed event rate into \`pltrack track - --tracks -\`"
  echo "(\`bench/latency.cpp\`: the replay is \`pltrack replay\`'s, in the harness's"
  echo "process so that both use one clock). Per check tick: the time from the"
  echo "stream passing the tick's time to the tick's first row on the tracker's"
  echo "standard output. A tick is decided by the first event past it, so the"
  echo "delay includes the wait for that event. CPU load: the tracker's CPU"
  echo "seconds per second of replay (start-up included). $(date -u +%Y-%m-%d),"
  echo "$(nproc) CPUs ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')),"
  echo "core-to-core round trip ${rt_before} ns before, ${rt_after} ns after."
  echo
  echo "| input | events/s | backend | ticks | median ms | p99 ms | max ms | p99 from the write ms | CPU load | replay late ms |"
  echo "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|"
  for r in "${rows[@]}"; do
    read -r f rate be ticks med p99 max cpu late rss smed sp99 <<<"$r"
    echo "| $(basename "$f") | $rate | $be | $ticks | $med | $p99 | $max | $sp99 | $cpu | $late |"
  done
  echo
  echo "Overload (\`--max-lag-ms 50\`): $(basename "$gen4"), the robust preset, whose whole run takes"
  echo "${g_wall} s here (${capacity} events/s), replayed at three times that (${over_rate} events/s,"
  echo "looped); \`--stream-speed ${over_speed}\` tells the tracker the replay's pace. Delays from"
  echo "the schedule (the replay itself, sharing the 2 CPUs, falls behind it by up to the"
  echo "replay's lateness) and from the write that carried the tick's first later event."
  echo
  echo "| replay s | ticks | median ms | p99 ms | max ms | p99 from the write ms | replay late ms | peak RSS MB |"
  echo "|---:|---:|---:|---:|---:|---:|---:|---:|"
  for r in "${over[@]}"; do
    read -r wall f rate be ticks med p99 max cpu late rss smed sp99 <<<"$r"
    echo "| $wall | $ticks | $med | $p99 | $max | $sp99 | $late | $rss |"
  done
  echo
  echo "Reproduce: \`scripts/latency.sh\`; one cell:"
  echo "\`$build/bench/bench_latency $pl FILE RATE BACKEND --wall S\`."
  echo "<!-- latency:end -->"
)
echo "$table"
. scripts/doc-block.sh
echo "$table" | doc_block_put latency "$out"
echo "latency.sh: wrote $out" >&2
