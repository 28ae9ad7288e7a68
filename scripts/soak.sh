#!/usr/bin/env bash
# A live soak: the simulated 60 s flight replayed, looped, into
# `pltrack track - --tracks -` for MINUTES at SPEED times its pace
# (default: 30 minutes at 1x; `--minutes 10 --speed 3` the short form),
# with the tracker's RSS, open file descriptors and latest tick delay
# sampled every second (bench/latency.cpp --sample). Prints the samples'
# summary per minute and whether they stay flat: RSS of the last minute
# within 5 % (and 2 MB) of the second minute's, the same descriptors, the
# p99 delay of the last minute within 2x of the second's. The per-minute
# table goes into docs/performance.md (its soak block; --doc FILE elsewhere).
#   scripts/soak.sh [--minutes M] [--speed X] [--backend B] [--build DIR] [--out SAMPLES] [--doc FILE]
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=30 speed=1 backend=reference build=build-bench out="" doc=docs/performance.md
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) minutes="$2"; shift 2 ;;
    --speed) speed="$2"; shift 2 ;;
    --backend) backend="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --doc) doc="$2"; shift 2 ;;
    *) echo "usage: scripts/soak.sh [--minutes M] [--speed X] [--backend B] [--build DIR] [--out SAMPLES] [--doc FILE]" >&2; exit 2 ;;
  esac
done
if [ -f "$build/CMakeCache.txt" ]; then cmake -S . -B "$build" >/dev/null; else
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DPLTRACK_BUILD_TESTS=OFF >/dev/null; fi
cmake --build "$build" -j "$(nproc)" --target pltrack bench_latency >/dev/null
mkdir -p "$build/bench-data"
flight="$build/bench-data/flight-60s.bin"
[ -f "$flight" ] || "$build/pltrack" simulate powerline-flight --seed 1 --duration 60 --out "$flight" --quiet
events=$("$build/pltrack" info "$flight" | sed -E 's/.*"events": ([0-9]+).*/\1/')
rate=$(awk -v e="$events" -v s="$speed" 'BEGIN {printf "%.0f", e / 60 * s}')
[ -n "$out" ] || out="$build/soak-$(date -u +%Y%m%dT%H%M%S).txt"
echo "soak: $minutes min of the flight at ${speed}x ($rate events/s), backend $backend; samples in $out"
line=$("$build/bench/bench_latency" "$build/pltrack" "$flight" "$rate" "$backend" --wall "$((minutes * 60))" --from 0 --lead 1 --sample "$out")
echo "soak: $line"
summary=$(awk -v minutes="$minutes" '
  { m = int(($1 - 1) / 60) + 1; if (m > minutes) next; n[m]++; rss[m] = ($2 > rss[m] ? $2 : rss[m]); fd_lo[m] = (n[m] == 1 || $3 < fd_lo[m]) ? $3 : fd_lo[m];
    fd_hi[m] = ($3 > fd_hi[m] ? $3 : fd_hi[m]); lag[m, n[m]] = $4 }
  END {
    print "| minute | max RSS MB | descriptors | median delay ms | p99 delay ms |"
    print "|---:|---:|---|---:|---:|"
    for (m = 1; m in n; m++) {
      k = n[m]; for (i = 1; i <= k; i++) v[i] = lag[m, i]
      for (i = 2; i <= k; i++) { x = v[i]; for (j = i - 1; j >= 1 && v[j] > x; j--) v[j + 1] = v[j]; v[j + 1] = x }
      med[m] = v[int((k + 1) / 2)]; p99[m] = v[int(k * 0.99 + 0.999)]
      printf "| %d | %.1f | %s | %.3f | %.3f |\n", m, rss[m] / 1024, fd_lo[m] "-" fd_hi[m], med[m], p99[m]
      last = m
    }
    ref = (last >= 2) ? 2 : 1
    flat = (rss[last] <= rss[ref] * 1.05 + 2048) && (fd_lo[last] == fd_lo[ref] && fd_hi[last] == fd_hi[ref]) && (p99[last] <= 2 * p99[ref] + 1)
    printf "\nsoak: %s (RSS %.1f -> %.1f MB, descriptors %s -> %s, p99 delay %.3f -> %.3f ms; minute %d against minute %d)\n",
      flat ? "flat" : "NOT FLAT", rss[ref] / 1024, rss[last] / 1024, fd_lo[ref] "-" fd_hi[ref], fd_lo[last] "-" fd_hi[last], p99[ref], p99[last], last, ref
  }' "$out")
echo "$summary"
rt=$("$build/bench/core_latency" --max-pairs 1 2>/dev/null | awk '{print $3}')
{
  echo "<!-- soak:begin (scripts/soak.sh) -->"
  echo "## Soak (\`scripts/soak.sh\`)"
  echo
  echo "Generated on $(date -u +%Y-%m-%d): \`scripts/soak.sh --minutes $minutes --speed $speed --backend $backend\`, the 60 s flight looped into \`pltrack track - --tracks -\` at $rate events/s, $(nproc) CPUs ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')), core-to-core round trip ${rt:-?} ns after the run. Sampled every second: the tracker's RSS and open descriptors, the latest tick's delay. Flat: the last minute's RSS within 5 % (+2 MB) of the second minute's, the same descriptors, p99 delay within 2x (+1 ms)."
  echo
  echo "$summary"
  echo "<!-- soak:end -->"
} | { . scripts/doc-block.sh; doc_block_put soak "$doc"; }
echo "soak: wrote $doc" >&2
case "$summary" in *"soak: flat"*) exit 0 ;; *) exit 1 ;; esac
