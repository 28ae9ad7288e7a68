#!/usr/bin/env bash
# Runs every benchmark of the tracker's steps (bench/bench_steps, medians of
# several repetitions), a whole-process run of `pltrack track` per backend
# (medians of several runs), the memory check (peak RSS of a 60 s flight
# within 1.2x of a 6 s one), the backends and thread counts against each
# other (whole-process runs taking turns, bench_tbb's thread scaling and
# real-time factors, bench_backends' opencl against the reference in
# memory) with the targets checked from those figures, and writes
# docs/performance.md.
#
#   scripts/bench.sh [--build DIR] [--baseline DIR] [--runs N] [--rounds N] [--out FILE]
#   --baseline DIR: the build folder of an older version; its pltrack runs
#                   beside this one, in the same run, for the ratios.
#   --rounds N:     rounds of the backends' whole-process runs (default 7;
#                   the gen4 scene, 1-2 s a run, a third of them).
# Exits 1 when the memory check fails.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-bench baseline="" runs=3 rounds=7 out=docs/performance.md
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --baseline) baseline="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "usage: scripts/bench.sh [--build DIR] [--baseline DIR] [--runs N] [--rounds N] [--out FILE]" >&2; exit 2 ;;
  esac
done
data="${PLTRACK_DATA_DIR:-../shared/data}"
if [ -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" >/dev/null  # an existing build keeps its options
else
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DPLTRACK_BUILD_TESTS=OFF >/dev/null
fi
cmake --build "$build" -j "$(nproc)" --target pltrack bench_steps bench_tbb bench_backends core_latency >/dev/null
pl="$build/pltrack"
work="$build/bench-data"
mkdir -p "$work"

# Inputs: simulated flights (6 s and 60 s, seed 1) and AprilTag as .bin.
for secs in 6 60; do
  f="$work/flight-${secs}s.bin"
  [ -f "$f" ] || "$pl" simulate powerline-flight --seed 1 --duration "$secs" --out "$f" --quiet
done
inputs=("$work/flight-60s.bin")
if [ -f "$data/davis346_apriltag.txt" ]; then
  [ -f "$work/apriltag.bin" ] || "$pl" convert "$data/davis346_apriltag.txt" "$work/apriltag.bin" --quiet
  inputs+=("$work/apriltag.bin")
fi
backends=(reference)
"$pl" devices >/dev/null 2>&1 && backends+=(opencl)
# The dense scenes: dense-64 (5 s, seed 1) and a high-rate gen4 scene
# (1280x720, 256 lines, 6.9 M events in 0.2 s: 35 M events/s).
dense="$work/dense-64-5s.bin" gen4="$work/gen4-0.2s.bin"
[ -f "$dense" ] || "$pl" simulate dense-64 --seed 1 --duration 5 --out "$dense" --quiet
[ -f "$gen4" ] || "$pl" simulate dense-64 --seed 1 --duration 0.2 --sensor 1280x720 --set lines=256 \
  --set speed_px_s=200 --set length_min_px=150 --set length_max_px=400 --set noise_rate=1 --out "$gen4" --quiet
# Thread counts: 1, 2, 4, ... below the hardware threads, and all of them.
threads="" t=1
while [ "$t" -lt "$(nproc)" ]; do threads="$threads $t"; t=$((t * 2)); done
threads="${threads# } $(nproc)"

cpu="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"

# Per-step benchmarks: median of 5 repetitions. The JSON has one member per
# line; the medians go to "name items_per_second real_time time_unit cpu_time" lines.
json="$work/bench_steps.json" medians="$work/bench_steps.medians"
PLTRACK_BENCH_FLIGHT="$work/flight-6s.bin" PLTRACK_DATA_DIR="$data" "$build/bench/bench_steps" \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 \
  --benchmark_out="$json" --benchmark_out_format=json >"$work/bench_steps.log" 2>&1
awk -F': ' '
  /^ *"name":/ { gsub(/[",]/, "", $2); name = $2; ips = 0 }
  /^ *"real_time":/ { gsub(/,/, "", $2); rt = $2 }
  /^ *"cpu_time":/ { gsub(/,/, "", $2); cpu = $2 }
  /^ *"time_unit":/ { gsub(/[",]/, "", $2); unit = $2 }
  /^ *"items_per_second":/ { gsub(/,/, "", $2); ips = $2 }
  /^ *}/ { if (name ~ /_median$/) { sub(/_median$/, "", name); sub(/\/process_time$/, "", name); print name, ips, rt, unit, cpu; name = "" } }
' "$json" >"$medians"

# median_of "numbers..."
median_of() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print (NR%2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }

# One whole-process run: prints "wall_s cpu_s peak_rss_kb" (cpu: user + system).
# CPU time from getrusage (/usr/bin/time prints it to 10 ms, a tenth of an
# AprilTag run); peak RSS from /usr/bin/time, whose small image is what a
# forked child starts from (a Python parent's would count in the child's).
one_run() {
  python3 - "$work/rss.txt" "$@" <<'PY'
import resource, subprocess, sys, time
rss_file, binary, backend, events = sys.argv[1:5]
# Only this run's CPU time: the interpreter's own start-up can leave waited-for
# children in RUSAGE_CHILDREN (about 60 ms here, half an AprilTag run).
before = resource.getrusage(resource.RUSAGE_CHILDREN)
start = time.monotonic()
subprocess.run(["/usr/bin/time", "-f", "%M", "-o", rss_file, binary, "track", events, "--preset", "paper", "--backend", backend, "--quiet"],
               stdout=subprocess.DEVNULL, check=True)
wall = time.monotonic() - start
r = resource.getrusage(resource.RUSAGE_CHILDREN)
cpu = (r.ru_utime - before.ru_utime) + (r.ru_stime - before.ru_stime)
print(f"{wall:.3f} {cpu:.3f} {open(rss_file).read().split()[-1]}")
PY
}
events_of() { "$pl" track "$1" --quiet --summary "$work/s.json" >/dev/null && grep -o '"events": [0-9]*' "$work/s.json" | head -1 | grep -o '[0-9]*$'; }

# whole[key]="Mev/s by cpu time, median cpu s, median wall s, max rss kB, events"
declare -A whole
# measure BACKEND INPUT KEY BIN [KEY BIN]: the builds' runs alternate run by
# run, so that both see the same machine load (this VM's other jobs change
# a run's CPU time by up to 2x within minutes: blocks of runs per build
# compared different loads).
measure() {
  local be="$1" in="$2" n k w c r
  shift 2
  n=$(events_of "$in")
  local -A walls cpus rss
  local keys=() bins=()
  while [ $# -gt 0 ]; do
    keys+=("$1")
    bins+=("$2")
    shift 2
  done
  for _ in $(seq "$runs"); do
    for k in "${!keys[@]}"; do
      read -r w c r < <(one_run "${bins[$k]}" "$be" "$in")
      walls[$k]="${walls[$k]:-} $w"
      cpus[$k]="${cpus[$k]:-} $c"
      [ "$r" -gt "${rss[$k]:-0}" ] && rss[$k]=$r
    done
  done
  for k in "${!keys[@]}"; do
    # shellcheck disable=SC2086  # the lists split into their numbers
    w=$(median_of ${walls[$k]})
    # shellcheck disable=SC2086
    c=$(median_of ${cpus[$k]})
    whole[${keys[$k]}]="$(awk -v n="$n" -v c="$c" 'BEGIN {printf "%.2f", (c > 0) ? n / c / 1e6 : 0}') $c $w ${rss[$k]} $n"
  done
}
for in in "${inputs[@]}"; do
  for be in "${backends[@]}"; do
    if [ -n "$baseline" ]; then
      measure "$be" "$in" "new $be $in" "$pl" "old $be $in" "$baseline/pltrack"
    else
      measure "$be" "$in" "new $be $in" "$pl"
    fi
  done
done
measure reference "$work/flight-6s.bin" rss6 "$pl"
read -r _ _ _ rss6 _ <<<"${whole[rss6]}"
read -r _ _ _ rss60 _ <<<"${whole[new reference $work/flight-60s.bin]}"
rss_ratio=$(awk -v a="$rss60" -v b="$rss6" 'BEGIN {printf "%.2f", a / b}')
rss_ok=$(awk -v r="$rss_ratio" 'BEGIN {print (r <= 1.2) ? "yes" : "NO"}')

# Backends and threads: whole-process runs taking turns round after round
# (scripts/bench-tbb-cli.sh: wall time, the per-round ratio to the same
# build's reference), then in one process (bench_tbb: thread scaling, real-
# time factors; bench_backends: opencl against the reference, interleaved).
cli="$work/backends.md" tsv="$work/backends.tsv"
: >"$cli"
: >"$tsv"
cli_inputs=("$work/flight-60s.bin" "$dense")
[ -f "$work/apriltag.bin" ] && cli_inputs+=("$work/apriltag.bin")
cli_args=(--pltrack "$pl" --threads "$threads" --designs "coarse fine" --opencl --tsv "$tsv")
[ -n "$baseline" ] && cli_args+=(--baseline "$baseline/pltrack")
scripts/bench-tbb-cli.sh "${cli_args[@]}" --rounds "$rounds" "${cli_inputs[@]}" >>"$cli"
scripts/bench-tbb-cli.sh "${cli_args[@]}" --rounds "$(( (rounds + 2) / 3 ))" "$gen4" >>"$cli"
# The same with another process holding a core (a busy loop on the last CPU):
# the tbb backend with every thread, as `auto` runs it, against the reference.
busy_md="$work/busy.md" busy_tsv="$work/busy.tsv"
: >"$busy_md"
: >"$busy_tsv"
if [ "$(nproc)" -ge 2 ]; then
  scripts/bench-tbb-cli.sh --pltrack "$pl" --threads "$(nproc)" --busy --tsv "$busy_tsv" --rounds "$rounds" \
    "$dense" "$work/flight-60s.bin" >>"$busy_md"
fi
"$build/bench/bench_tbb" --input "$work/flight-60s.bin" --input "$dense" --input "$gen4" \
  --repetitions "$rounds" --benchmark_enable_random_interleaving=true --benchmark_color=false >"$work/bench_tbb.log" 2>&1
PLTRACK_DATA_DIR="$data" "$build/bench/bench_backends" --long "$dense" --batches 65536 --repetitions $((2 * rounds - 1)) \
  --benchmark_enable_random_interleaving=true --benchmark_filter='batch:65536' \
  --benchmark_color=false >"$work/bench_backends.log" 2>&1

step() {  # step NAME -> "items_per_second real_time time_unit cpu_time" of the median
  awk -v n="$1" '$1 == n {print $2, $3, $4, $5}' "$medians"
}
ns_per_event() { awk -v r="$1" 'BEGIN {if (r > 0) printf "%.1f", 1e9 / r; else printf "-"}'; }
meps() { awk -v r="$1" 'BEGIN {if (r > 0) printf "%.2f", r / 1e6; else printf "-"}'; }

# tsv_field INPUT BACKEND COLUMN: one field of bench-tbb-cli.sh's --tsv lines
# (3 events, 4 scene s, 5 median wall, 6 best wall, 7 CPU, 8 ratio median,
# 9 and 10 its quartiles, 11 the lowest ratio of a round).
tsv_field() { awk -F'\t' -v i="$1" -v b="$2" -v c="$3" '$1 == i && $2 == b {print $c}' "$tsv"; }
# backends_table LOG: the first Markdown table of a benchmark's output.
backends_table() { awk '/^\|/ {p = 1; print; next} p {exit}' "$1"; }
backends_section() {
  echo "Whole-process runs of \`pltrack track FILE --backend B --quiet\` (no output files), every"
  echo "configuration once per round, round after round (\`scripts/bench-tbb-cli.sh\`): events/s by"
  echo "wall time (the figure that counts for a parallel backend), CPU time beside it; the real-time"
  echo "factor is seconds of scene per second of wall time; the last column is each row's speed-up over"
  echo "its own build's reference in the same round, the median and quartiles over the rounds."
  echo "$rounds rounds ($(( (rounds + 2) / 3 )) for gen4); CPU time from \`/usr/bin/time\` (10 ms steps)."
  echo
  sed -e '/^machine:/d' -e 's/^input: \(.*\); load before: \(.*\)$/\n**\1**; load before: \2/' \
      -e 's/^load after: \(.*\)$/load after: \1\n/' "$cli"
  echo
  if [ -s "$busy_md" ]; then
    echo "### With a busy core"
    echo
    echo "The same runs while a busy loop holds the last CPU (\`scripts/bench-tbb-cli.sh --busy\`): the"
    echo "tbb backend with every thread, as \`--backend auto\` runs it, goes solo (docs/tbb.md, \"A busy"
    echo "core\"); the round trips are taken beside the busy loop."
    echo
    sed -e '/^machine:/d' -e 's/^input: \(.*\); load before: \(.*\)$/\n**\1**; load before: \2/' \
        -e 's/^load after: \(.*\)$/load after: \1\n/' "$busy_md"
    echo
  fi
  echo "### In one process: thread scaling and real-time factors (\`bench/bench_tbb\`)"
  echo
  echo "\`run_track\` as the command line runs it (decoding, filter, match, commit, ticks; no"
  echo "process start), wall time, medians of $rounds runs, the runs of all rows interleaved at random"
  echo "(core-to-core round trip after the runs: $(grep -o 'core-to-core round trip[^:]*: [0-9]* ns' "$work/bench_tbb.log" | head -1 | sed 's/.*: //')):"
  echo
  backends_table "$work/bench_tbb.log"
  echo
  echo "### opencl against the reference in memory (\`bench/bench_backends\`, batch 65,536)"
  echo
  echo "Both backends on the same decoded events, repetitions interleaved at random, medians of"
  echo "$((2 * rounds - 1)) runs; the device: $(grep -o 'OpenCL device: .*' "$work/bench_backends.log" | head -1 | cut -d' ' -f3-)."
  echo
  backends_table "$work/bench_backends.log"
  echo
  echo "### Targets, from the figures above"
  echo
  met() { awk -v a="$1" -v b="$2" 'BEGIN {print (a != "" && a + 0 >= b) ? "yes" : "no"}'; }
  # trips INPUT: the round trips printed before and after an input's rounds (the placement).
  # trips INPUT [FILE]: from FILE (default: the backends' runs).
  trips() { awk -v f="$1" 'index($0, "input: " f " ") == 1 {p = 1} p && /core-to-core round trip/ {sub(/.*core-to-core round trip: /, ""); r = r (r ? ", " : "") $0; if (++n == 2) exit} END {print r}' "${2:-$cli}"; }
  local t2="tbb --threads $(nproc)" in m lo wa wd wf oa od auto
  auto=$("$pl" track "$work/flight-6s.bin" --quiet --summary /dev/stdout 2>/dev/null | sed -n 's/.*"backend": "\([a-z]*\)".*/\1/p')
  echo "| target | input | measured (this run): median of the per-round ratios (lowest round) | core-to-core round trip before, after | met |"
  echo "|---|---|---|---|---|"
  # The noise floor: the reference against itself in the same rounds ("reference
  # again"), its median and lowest round.
  floor() { echo "$(tsv_field "$1" "reference again" 8)x ($(tsv_field "$1" "reference again" 11)x)"; }
  # beyond_noise MEDIAN LOWEST FLOOR: never slower than the reference beyond noise
  # when the median is at least 1.0x and the lowest round at least the lower of
  # 0.95x and the reference's own lowest round against itself in the same run.
  beyond_noise() { awk -v m="$1" -v lo="$2" -v f="$3" 'BEGIN {if (f == "" || f > 0.95) f = 0.95; print (m != "" && m + 0 >= 1.0 && lo + 0 >= f) ? "yes" : "no"}'; }
  echo "| the reference against itself (\`reference again\`): the noise floor of the rows below | each input | $(for in in "$dense" "$work/flight-60s.bin" "$gen4" "$work/apriltag.bin"; do [ -f "$in" ] && printf '%s %s; ' "$(basename "$in" .bin)" "$(floor "$in")"; done | sed 's/; $//') | | |"
  for in in "$dense" "$work/flight-60s.bin" "$gen4"; do
    m=$(tsv_field "$in" "$t2" 8) lo=$(tsv_field "$in" "$t2" 11)
    echo "| tbb with every thread ($(nproc)), whole process: >= 1.5x the reference, >= 1.0x in every round | $(basename "$in") | ${m:-?}x (${lo:-?}x; the reference against itself $(floor "$in")) | $(trips "$in") | $(met "$m" 1.5) / $(met "$lo" 1.0) |"
  done
  for in in "$dense" "$work/flight-60s.bin" "$gen4" "$work/apriltag.bin"; do
    [ -f "$in" ] || continue
    m=$(tsv_field "$in" "$t2" 8) lo=$(tsv_field "$in" "$t2" 11)
    echo "| \`--backend auto\` (here: ${auto:-?}, the tbb row) never slower than the reference beyond noise (median >= 1.0x, lowest round >= the reference's own lowest against itself, or 0.95x if that is higher) | $(basename "$in") | ${m:-?}x (${lo:-?}x; the reference against itself $(floor "$in")) | $(trips "$in") | $(beyond_noise "$m" "$lo" "$(tsv_field "$in" "reference again" 11)") |"
  done
  for in in "$dense" "$work/flight-60s.bin"; do
    [ -s "$busy_tsv" ] || break
    m=$(awk -F'\t' -v i="$in" -v b="$t2" '$1 == i && $2 == b {print $8}' "$busy_tsv")
    lo=$(awk -F'\t' -v i="$in" -v b="$t2" '$1 == i && $2 == b {print $11}' "$busy_tsv")
    bm=$(awk -F'\t' -v i="$in" '$1 == i && $2 == "reference again" {print $8 "x (" $11 "x)"}' "$busy_tsv")
    echo "| tbb with every thread ($(nproc)) while a busy loop holds a core: never slower than the reference beyond noise (median >= 0.95x) | $(basename "$in") | ${m:-?}x (${lo:-?}x; the reference against itself ${bm:-?}) | $(trips "$in" "$busy_md") (beside the busy loop) | $(met "$m" 0.95) |"
  done
  wa=$(tsv_field "$work/apriltag.bin" opencl 8) wd=$(tsv_field "$dense" opencl 8) wf=$(tsv_field "$work/flight-60s.bin" opencl 8)
  oa=$(awk -F'|' '$2 ~ /apriltag/ {gsub(/ /, "", $7); print $7}' "$work/bench_backends.log" | head -1)
  od=$(awk -F'|' '$2 ~ /dense-64-5s/ {gsub(/ /, "", $7); print $7}' "$work/bench_backends.log" | head -1)
  echo "| opencl on PoCL, whole process: >= 1.0x the reference | AprilTag, dense-64, flight | ${wa:-?}x, ${wd:-?}x, ${wf:-?}x (in memory: AprilTag ${oa:-?}x, dense-64 ${od:-?}x) | | $(met "$wa" 1.0) / $(met "$wd" 1.0) / $(met "$wf" 1.0) |"
  echo "| best backend, whole process, 60 s flight >= 20 M events/s | flight | $(awk -v n="$(tsv_field "$work/flight-60s.bin" reference 3)" -v w="$(tsv_field "$work/flight-60s.bin" "$t2" 5)" 'BEGIN {if (w > 0) printf "%.2f", n / w / 1e6}') M events/s (tbb, median wall) | | $(met "$(awk -v n="$(tsv_field "$work/flight-60s.bin" reference 3)" -v w="$(tsv_field "$work/flight-60s.bin" "$t2" 5)" 'BEGIN {if (w > 0) print n / w / 1e6}')" 20) |"
}

# The blocks other scripts own (latency.sh, bench-batch.sh, soak.sh), before the file is rewritten.
. scripts/doc-block.sh
kept_blocks=$(doc_blocks "$out")

{
  echo "# Performance"
  echo
  echo "Generated by \`scripts/bench.sh$([ -n "$baseline" ] && echo " --baseline OLD_BUILD")\` on $(date -u +%Y-%m-%d)."
  echo "Machine: $cpu, $(nproc) hardware threads (a shared VM: other jobs ran at the same time;"
  echo "load average before the run: $load_before). Release build, one thread."
  echo "Benchmarks: medians of 5 repetitions, events/s from the thread's CPU time (Google Benchmark's"
  echo "default; the machine is shared, so wall time mostly measures the other jobs)."
  echo "Whole-process runs: medians of $runs runs; events/s from user + system CPU time, wall time beside it."
  echo
  echo "## Steps (bench/bench_steps), against the paper's TX2 figures"
  echo
  echo "| step | benchmark | M events/s | ns per event | paper (TX2), ns per event |"
  echo "|---|---|---:|---:|---:|"
  row() {  # row LABEL BENCH PAPER
    local ips
    read -r ips _ _ <<<"$(step "$2")"
    echo "| $1 | \`$2\` | $(meps "${ips:-0}") | $(ns_per_event "${ips:-0}") | $3 |"
  }
  row "filter (§3), AprilTag" BM_Filter/apriltag 276.6
  row "filter (§3), flight" BM_Filter/flight 276.6
  row "line addition (§4), 1 line" BM_LineAddition/1 1369.8
  row "line addition (§4), 64 lines" BM_LineAddition/64 1369.8
  row "cluster addition (§5), 1 cluster" BM_ClusterAddition/1 744.0
  row "cluster addition (§5), 64 clusters" BM_ClusterAddition/64 744.0
  row "cluster creation (§6)" BM_ClusterCreation 585.7
  row "whole tracker, AprilTag (in memory)" BM_Track/reference/apriltag 3100
  row "whole tracker, flight (in memory)" BM_Track/reference/flight 3100
  echo
  echo "The paper's figures are per event on a Jetson TX2 (one core); ours are on the machine above."
  echo
  echo "## Per-event cost against the number of objects present"
  echo
  echo "The reference backend finds candidates through a grid (reference/match_index.hpp);"
  echo "\`*Scan\` tests every object (match_event), for comparison."
  echo
  echo "| objects | line addition ns | line, scan ns | cluster addition ns | cluster, scan ns |"
  echo "|---:|---:|---:|---:|---:|"
  for n in 1 2 4 8 16 32 64; do
    cells=""
    for b in BM_LineAddition BM_LineAdditionScan BM_ClusterAddition BM_ClusterAdditionScan; do
      read -r ips _ _ <<<"$(step "$b/$n")"
      cells="$cells | $(ns_per_event "${ips:-0}")"
    done
    echo "| $n$cells |"
  done
  l1=$(step BM_LineAddition/1 | cut -d' ' -f1) l64=$(step BM_LineAddition/64 | cut -d' ' -f1)
  c1=$(step BM_ClusterAddition/1 | cut -d' ' -f1) c64=$(step BM_ClusterAddition/64 | cut -d' ' -f1)
  echo
  echo "Cost with 64 objects / cost with 1: lines $(awk -v a="$l1" -v b="$l64" 'BEGIN {printf "%.2f", a / b}')x,"
  echo "clusters $(awk -v a="$c1" -v b="$c64" 'BEGIN {printf "%.2f", a / b}')x (target: at most 2x)."
  echo
  echo "## One periodic check (§8)"
  echo
  echo "| lines | CPU time per check | M line events/s |"
  echo "|---:|---:|---:|"
  for n in 1 4 16 64 256; do
    read -r ips _ unit cpu <<<"$(step "BM_Check/$n")"
    echo "| $n | $(awk -v c="${cpu:-0}" 'BEGIN {printf "%.1f", c}') ${unit:-} | $(meps "${ips:-0}") |"
  done
  echo
  echo "## Whole process: \`pltrack track INPUT --backend B --quiet\` (no output files)"
  echo
  if [ -n "$baseline" ]; then
    echo "| input | events | backend | M events/s | CPU s | wall s | peak RSS MB | before: M events/s | speed-up |"
    echo "|---|---:|---|---:|---:|---:|---:|---:|---:|"
  else
    echo "| input | events | backend | M events/s | CPU s | wall s | peak RSS MB |"
    echo "|---|---:|---|---:|---:|---:|---:|"
  fi
  for in in "${inputs[@]}"; do
    for be in "${backends[@]}"; do
      read -r e c w r n <<<"${whole[new $be $in]}"
      line="| $(basename "$in") | $n | $be | $e | $c | $w | $(awk -v r="$r" 'BEGIN {printf "%.1f", r / 1024}') |"
      if [ -n "$baseline" ]; then
        read -r oe _ _ _ _ <<<"${whole[old $be $in]}"
        line="$line $oe | $(awk -v a="$e" -v b="$oe" 'BEGIN {printf "%.2fx", a / b}') |"
      fi
      echo "$line"
    done
  done
  echo
  echo "## Backends and threads"
  echo
  backends_section
  echo
  echo "## Memory"
  echo
  echo "Peak RSS, reference backend: 6 s flight $(awk -v r="$rss6" 'BEGIN {printf "%.1f", r / 1024}') MB,"
  echo "60 s flight $(awk -v r="$rss60" 'BEGIN {printf "%.1f", r / 1024}') MB: ratio $rss_ratio (bound 1.2: met: $rss_ok)."
  echo
  echo "## Reproduce"
  echo
  echo '```'
  echo "scripts/bench.sh                      # writes docs/performance.md"
  echo "scripts/bench.sh --baseline OLD/build # an older build's pltrack beside this one"
  echo "build-bench/bench/bench_steps --benchmark_filter=BM_Filter"
  echo "scripts/bench-tbb-cli.sh --rounds 11 --opencl FILE.bin   # backends taking turns, whole process"
  echo "build-bench/bench/bench_tbb --input FILE.bin --repetitions 7 --benchmark_enable_random_interleaving=true"
  echo "build-bench/bench/core_latency          # the round trip of a cache line between CPU 0 and the others"
  echo '```'
  # The live latency, batch and soak tables are their scripts': kept as they were.
  if [ -n "$kept_blocks" ]; then
    echo
    echo "$kept_blocks"
  fi
} >"$out"
echo "bench.sh: wrote $out"
[ "$rss_ok" = yes ] || { echo "bench.sh: peak RSS ratio $rss_ratio exceeds 1.2" >&2; exit 1; }
