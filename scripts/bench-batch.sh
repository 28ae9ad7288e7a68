#!/usr/bin/env bash
# Many recordings at once: 8 simulated recordings (flights and dense
# scenes, 6 s each) tracked one after another with `pltrack track`, then
# with `pltrack batch --jobs 2`, then with pltrack.dask.track_many on a
# LocalCluster of 2 worker processes; median wall times of ROUNDS rounds
# (taking turns), the ratio to one after another, and the Dask path's
# overhead per recording against batch. Prints a markdown table and
# writes it into docs/performance.md (its batch block).
#   scripts/bench-batch.sh [--rounds N] [--build DIR] [--doc FILE]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=3 build=build doc=docs/performance.md
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --doc) doc="$2"; shift 2 ;;
    *) echo "usage: scripts/bench-batch.sh [--rounds N] [--build DIR] [--doc FILE]" >&2; exit 2 ;;
  esac
done
pl=$(realpath "$build/pltrack")
work="$build/bench-data/batch"
mkdir -p "$work/rec"
for s in 1 2 3 4; do
  [ -f "$work/rec/flight$s.bin" ] || "$pl" simulate powerline-flight --seed "$s" --duration 6 --quiet --out "$work/rec/flight$s.bin"
  [ -f "$work/rec/dense$s.bin" ] || "$pl" simulate dense-64 --seed "$s" --duration 6 --quiet --out "$work/rec/dense$s.bin"
done
# Dask's worker processes are spawned and import the main module again:
# the Dask round is a file with a main guard, not a script on stdin.
cat > "$work/dask_round.py" <<'PY'
import sys, time, distributed, pltrack.dask
if __name__ == "__main__":
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None) as c, distributed.Client(c) as client:
        client.run(lambda: __import__("pltrack"))  # workers up and the module loaded: not part of the figure
        t = time.time()
        pltrack.dask.track_many([sys.argv[1]], sys.argv[2], client=client, force=True)
        print(int((time.time() - t) * 1000))
PY
now() { date +%s%N; }
median() { sort -g | awk '{v[NR]=$1} END {print (NR%2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
seq_t=() batch_t=() dask_t=()
for _ in $(seq "$rounds"); do
  s=$(now)
  for f in "$work"/rec/*.bin; do
    "$pl" track "$f" --backend reference --quiet --tracks "$work/seq.csv" --summary "$work/seq.json"
  done
  seq_t+=($(( ($(now) - s) / 1000000 )))
  s=$(now)
  "$pl" batch "$work/rec" --out "$work/out-batch" --jobs 2 --force --quiet
  batch_t+=($(( ($(now) - s) / 1000000 )))
  if [ -d "$build/python/pltrack" ]; then
    d=$(PYTHONPATH="$build/python" /usr/bin/python3 "$work/dask_round.py" "$work/rec" "$work/out-dask")
    dask_t+=("$d")
  fi
done
sm=$(printf '%s\n' "${seq_t[@]}" | median) bm=$(printf '%s\n' "${batch_t[@]}" | median)
rt=$("$build/bench/core_latency" --max-pairs 1 2>/dev/null | awk '{print $3}')
secs() { awk -v m="$1" 'BEGIN {printf "%.2f", m / 1000}'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.2fx", a / b}'; }
table=$(
  echo "<!-- batch:begin (scripts/bench-batch.sh) -->"
  echo "## Many recordings (\`scripts/bench-batch.sh\`)"
  echo
  echo "Generated on $(date -u +%Y-%m-%d). 8 recordings (4 flights, 4 dense-64; 6 s each), $(nproc) CPUs ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')), core-to-core round trip ${rt:-?} ns, medians of $rounds rounds taking turns; target: batch >= 1.8x one after another."
  echo
  echo "| run | wall s | vs one after another |"
  echo "|---|---:|---:|"
  echo "| \`pltrack track\`, one after another | $(secs "$sm") | 1.00x |"
  echo "| \`pltrack batch --jobs 2\` | $(secs "$bm") | $(ratio "$sm" "$bm") |"
  if [ ${#dask_t[@]} -gt 0 ]; then
    dm=$(printf '%s\n' "${dask_t[@]}" | median)
    echo "| \`pltrack.dask.track_many\`, LocalCluster of 2 processes | $(secs "$dm") | $(ratio "$sm" "$dm") |"
    echo
    echo "Dask's overhead against batch: $(awk -v d="$dm" -v b="$bm" 'BEGIN {printf "%.0f", (d - b) / 8}') ms per recording (2 tasks at a time; the cluster's start is not counted)."
  fi
  echo "<!-- batch:end -->"
)
echo "$table"
. scripts/doc-block.sh
echo "$table" | doc_block_put batch "$doc"
echo "bench-batch.sh: wrote $doc" >&2
