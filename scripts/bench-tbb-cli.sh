#!/usr/bin/env bash
# Whole-process runs of `pltrack track FILE --backend B --quiet` (no output
# files), the reference and the tbb backend with 1 and 2 threads, taking
# turns (round after round) so that all of them see the same machine load.
# Prints per configuration the median and the best wall time (from the
# clock in ns, not /usr/bin/time's 10 ms steps), the median CPU time (user +
# system), the events/s of each, and its speed-up over the same build's
# reference as the median of the per-round ratios (each round's two runs a
# few seconds apart: the host's load changes less within a round than
# between rounds), the real-time factor (seconds of scene per second of
# wall time, by the median wall), with the load average before and after.
# A row "reference again" runs the reference a second time in every round:
# its ratios to the first say how far two identical runs differ here (on
# the project's 2-vCPU VMs the lowest of 15 rounds was 0.71-0.84x on
# AprilTag), the noise floor the other rows are judged against. Each round
# starts one row later than the round before.
#
#   scripts/bench-tbb-cli.sh [--pltrack BIN] [--baseline BIN] [--rounds N] [--threads "1 2"]
#                            [--designs "coarse fine"] [--opencl] [--tsv FILE] FILE...
#   --designs LIST: rows of the tbb backend with every hardware thread in
#                   these designs too (--tbb-design; the default, medium,
#                   is the --threads rows').
#   --baseline BIN: an older build's pltrack, its reference and tbb rows
#                   in the same rounds (for before/after ratios).
#   --opencl:       an opencl row too (this build's, when `pltrack devices`
#                   finds a device).
#   --busy:         a busy loop pinned to the last CPU through every round
#                   (another process holding a core: docs/tbb.md, "A busy
#                   core"); the round trips printed are then taken beside it.
#   --tsv FILE:     appends one line per input and row, tab-separated: input,
#                   backend, events, scene s, median wall s, best wall s,
#                   median CPU s, and the per-round ratio to the reference
#                   (median, first and third quartile, lowest); scripts/bench.sh
#                   reads it for its targets.
set -euo pipefail
cd "$(dirname "$0")/.."
pl=build/pltrack base="" rounds=5 threads="1 2" designs="" opencl=0 tsv="" busy=0
while [ $# -gt 0 ]; do
  case "$1" in
    --pltrack) pl="$2"; shift 2 ;;
    --baseline) base="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --designs) designs="$2"; shift 2 ;;
    --opencl) opencl=1; shift ;;
    --busy) busy=1; shift ;;
    --tsv) tsv="$2"; shift 2 ;;
    --) shift; break ;;
    -*) echo "usage: scripts/bench-tbb-cli.sh [--pltrack BIN] [--baseline BIN] [--rounds N] [--threads LIST] [--designs LIST] [--opencl] [--busy] [--tsv FILE] FILE..." >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || { echo "bench-tbb-cli.sh: no input file" >&2; exit 2; }
tmp="$(mktemp -d)"
hog=""
trap 'rm -rf "$tmp"; [ -z "$hog" ] || kill "$hog" 2>/dev/null' EXIT
if [ "$busy" = 1 ]; then
  taskset -c "$(( $(nproc) - 1 ))" sh -c 'while :; do :; done' &
  hog=$!
  sleep 0.5
fi
median() { sort -g | awk '{v[NR]=$1} END {print (NR%2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
# Each configuration: "binary|backend arguments". The second is the
# reference again, the same binary and arguments as the first: its
# per-round ratio to the first is the noise floor of this machine in this
# run (an identical run is this much "slower" or "faster" by chance), the
# bar a figure must clear to be "beyond noise".
configs=("$pl|reference" "$pl|reference again")
for t in $threads; do configs+=("$pl|tbb --threads $t"); done
for d in $designs; do configs+=("$pl|tbb --tbb-design $d"); done
if [ "$opencl" = 1 ]; then
  if "$pl" devices >/dev/null 2>&1; then configs+=("$pl|opencl"); else echo "no OpenCL device: no opencl row" >&2; fi
fi
base_ref=0  # the index of the baseline's reference row
if [ -n "$base" ]; then
  base_ref=${#configs[@]}
  configs+=("$base|reference")
  for t in $threads; do configs+=("$base|tbb --threads $t"); done
fi
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) hardware threads; $rounds rounds$([ "$busy" = 1 ] && echo "; a busy loop on CPU $(( $(nproc) - 1 ))")"
# The round trip of a cache line between CPUs 0 and 1 (ns), before and after
# each input's rounds: the tbb rows depend on it (docs/tbb.md, "Two
# placements of the same VM"), and the host can change it during a run.
lat="$(dirname "$pl")/bench/core_latency"
round_trip() { if [ -x "$lat" ] && [ "$(nproc)" -ge 2 ]; then "$lat" --max-pairs 1 | awk '{print $3 " ns"}'; else echo "?"; fi; }
for in in "$@"; do
  events=$("$pl" track "$in" --quiet --summary "$tmp/s.json" >/dev/null && grep -o '"events": [0-9]*' "$tmp/s.json" | head -1 | grep -o '[0-9]*$')
  # The scene's length: last minus first event time (pltrack info's JSON).
  scene=$("$pl" info "$in" | tr ',' '\n' | awk -F': ' '/"t_first_us"/ {a = $2} /"t_last_us"/ {b = $2} END {printf "%.6f", (b - a) / 1e6}')
  echo "input: $in ($events events, $scene s of scene); load before: $(cut -d' ' -f1-3 /proc/loadavg); core-to-core round trip: $(round_trip)"
  n=${#configs[@]}
  for r in $(seq "$rounds"); do
    # Each round starts one configuration later than the one before, so
    # that no row always runs first, or always right after the same row.
    for j in $(seq 0 $(( n - 1 ))); do
      k=$(( (j + r - 1) % n ))
      bin="${configs[$k]%%|*}" args="${configs[$k]#*|}" args="${args% again}"
      # shellcheck disable=SC2086  # the arguments are several words
      t0=$(date +%s%N)
      /usr/bin/time -f '%e %U %S' -o "$tmp/t" "$bin" track "$in" --preset paper --backend $args --quiet >/dev/null
      t1=$(date +%s%N)
      read -r _ u s <"$tmp/t"
      awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.4f\n", (b - a) / 1e9}' >>"$tmp/wall.$k"
      awk -v u="$u" -v s="$s" 'BEGIN {print u + s}' >>"$tmp/cpu.$k"
    done
  done
  echo "load after: $(cut -d' ' -f1-3 /proc/loadavg); core-to-core round trip: $(round_trip)"
  printf '| backend | wall s (median) | wall s (best) | CPU s (median) | M ev/s, median wall | M ev/s, best wall | M ev/s, CPU | real-time factor | vs its reference, per round: median (quartiles; lowest) |\n'
  printf '|---|---:|---:|---:|---:|---:|---:|---:|---:|\n'
  for k in "${!configs[@]}"; do
    w=$(median <"$tmp/wall.$k") b=$(sort -g "$tmp/wall.$k" | head -1) c=$(median <"$tmp/cpu.$k")
    name="${configs[$k]#*|}"
    ref=0  # the reference row of the same build: this build's first, the baseline's after
    if [ "${configs[$k]%%|*}" != "$pl" ]; then
      name="$name (baseline)"
      ref=$base_ref
    fi
    # shellcheck disable=SC2016  # awk's own variables
    read -r vm vq1 vq3 vmin < <(paste "$tmp/wall.$ref" "$tmp/wall.$k" | awk '{print $1 / $2}' | sort -g |
      awk '{v[NR] = $1} END {q3 = int(3 * NR / 4); if (q3 < 1) q3 = 1; printf "%.3f %.3f %.3f %.3f\n", v[int((NR + 1) / 2)], v[int(NR / 4) + 1], v[q3], v[1]}')
    awk -v n="$events" -v w="$w" -v b="$b" -v c="$c" -v s="$scene" -v name="$name" -v vs="${vm}x ($vq1-$vq3; $vmin)" \
      'BEGIN {printf "| %s | %.3f | %.3f | %.2f | %.2f | %.2f | %.2f | %.2f | %s |\n", name, w, b, c, n / w / 1e6, n / b / 1e6, n / c / 1e6, s / w, vs}'
    if [ -n "$tsv" ]; then
      printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$in" "$name" "$events" "$scene" "$w" "$b" "$c" "$vm" "$vq1" "$vq3" "$vmin" >>"$tsv"
    fi
  done
  for k in "${!configs[@]}"; do rm -f "$tmp/wall.$k" "$tmp/cpu.$k"; done
done
