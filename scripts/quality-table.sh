#!/usr/bin/env bash
# Regenerates the measured tables of docs/quality.md: simulates every
# scenario (default parameters), tracks it with and without hibernation,
# evaluates both against the ground truth, and rewrites the part of
# docs/quality.md between the "quality-table" markers.
#
#   scripts/quality-table.sh            # uses build/pltrack, writes docs/quality.md
#   scripts/quality-table.sh --print    # only prints the tables
#   PLTRACK=build-x/pltrack OUT=out/q SEED=1 scripts/quality-table.sh
#   PRESET=robust scripts/quality-table.sh --print   # the same tables for another preset
#
# Everything is deterministic: the same code gives the same tables.
set -euo pipefail
cd "$(dirname "$0")/.."
PLTRACK=${PLTRACK:-build/pltrack}
OUT=${OUT:-out/quality}
SEED=${SEED:-1}
PRESET=${PRESET:-paper}  # --preset of every track run
SCENARIOS="powerline-flight rope-yaw parallel-pass texture-clutter dense-64 reversal fast-turn hover"
PRINT_ONLY=0
[ "${1:-}" = "--print" ] && PRINT_ONLY=1
[ -x "$PLTRACK" ] || { echo "quality-table: $PLTRACK not found (run scripts/build.sh or set PLTRACK)" >&2; exit 1; }
mkdir -p "$OUT"

# First value of a top-level key in one of pltrack's one-line JSON objects.
jget() { grep -o "\"$2\": [-0-9.a-z]*" "$1" | head -1 | sed 's/.*: //'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.1fx", a / b; else printf "-" }'; }

# run NAME SCENARIO SEED [--set ...]: simulate, track on/off, evaluate; files under $OUT/NAME.*
run() {
  local name=$1 scenario=$2 seed=$3
  shift 3
  "$PLTRACK" simulate "$scenario" --seed "$seed" "$@" --out "$OUT/$name.bin" --truth "$OUT/$name.truth.csv" \
    --summary "$OUT/$name.sim.json" --quiet
  "$PLTRACK" track "$OUT/$name.bin" --preset "$PRESET" --tracks "$OUT/$name.on.csv" --summary "$OUT/$name.on.track.json" --quiet
  "$PLTRACK" track "$OUT/$name.bin" --preset "$PRESET" --no-hibernation --tracks "$OUT/$name.off.csv" \
    --summary "$OUT/$name.off.track.json" --quiet
  for h in on off; do
    "$PLTRACK" evaluate --tracks "$OUT/$name.$h.csv" --truth "$OUT/$name.truth.csv" --summary "$OUT/$name.$h.json" >/dev/null
  done
}

row() {  # row NAME LABEL: two table rows (hibernation on, off)
  local name=$1 label=$2 on="$OUT/$1.on.json" off="$OUT/$1.off.json"
  local events duration
  events=$(jget "$OUT/$name.sim.json" events)
  duration=$(jget "$OUT/$name.sim.json" duration_s)
  for h in on off; do
    local j="$OUT/$name.$h.json" r=""
    [ "$h" = on ] && r=$(ratio "$(jget "$on" mean_lifetime_s)" "$(jget "$off" mean_lifetime_s)")
    printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' \
      "$([ "$h" = on ] && echo "$label" || echo "")" "$h" "$(jget "$j" ids)" \
      "$(jget "$j" mean_lifetime_s)" "$r" "$(jget "$j" mean_true_lifetime_s)" "$(jget "$j" coverage)" \
      "$(jget "$j" coverage_still)" "$(jget "$j" ids_per_true_line)" "$(jget "$j" id_switches)" \
      "$(jget "$j" spurious_fraction)" "$(jget "$j" position_rmse_px)" "$(jget "$j" angle_rmse_deg)" \
      "$([ "$h" = on ] && awk -v e="$events" -v d="$duration" 'BEGIN { printf "%.2f M / %.0f s", e / 1e6, d }' || echo "")"
  done
}

tables() {
  echo "Scenarios at their defaults, seed $SEED (\`pltrack simulate SCENARIO --seed $SEED\`), tracked by the"
  echo "reference backend with preset $PRESET, hibernation on and off (\`--no-hibernation\`)."
  echo
  echo "| scenario | hib. | IDs | mean life s | ratio | true-ID life s | coverage | cov. still | IDs / line | switches | spurious | pos. RMSE px | angle RMSE deg | events |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  for s in $SCENARIOS; do row "$s" "$s"; done
  echo
  echo "powerline-flight over seeds 1-5 (different flights: moves, turns, pauses):"
  echo
  echo "| seed | mean life on s | mean life off s | ratio | true-ID life on s | true-ID life off s | coverage on | coverage off | IDs / line on | IDs / line off |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for seed in 1 2 3 4 5; do
    local n="pf-seed$seed"
    [ "$seed" = "$SEED" ] && n=powerline-flight || run "$n" powerline-flight "$seed"
    local on="$OUT/$n.on.json" off="$OUT/$n.off.json"
    printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$seed" "$(jget "$on" mean_lifetime_s)" \
      "$(jget "$off" mean_lifetime_s)" "$(ratio "$(jget "$on" mean_lifetime_s)" "$(jget "$off" mean_lifetime_s)")" \
      "$(jget "$on" mean_true_lifetime_s)" "$(jget "$off" mean_true_lifetime_s)" "$(jget "$on" coverage)" \
      "$(jget "$off" coverage)" "$(jget "$on" ids_per_true_line)" "$(jget "$off" ids_per_true_line)"
  done
  echo
  echo "parallel-pass against the speed across the lines (\`--set cross_speed_px_s=V\`, hibernation on):"
  echo
  echo "| px/s | events | passed filter | IDs | coverage | IDs / line | mean life s | pos. RMSE px |"
  echo "|---|---|---|---|---|---|---|---|"
  for v in 1 2 3 4 5 8; do
    local n="pp-v$v"
    run "$n" parallel-pass "$SEED" --set cross_speed_px_s=$v
    printf '| %s | %s | %s | %s | %s | %s | %s | %s |\n' "$v" "$(jget "$OUT/$n.sim.json" events)" \
      "$(jget "$OUT/$n.on.track.json" events_passed_filter)" "$(jget "$OUT/$n.on.json" ids)" \
      "$(jget "$OUT/$n.on.json" coverage)" "$(jget "$OUT/$n.on.json" ids_per_true_line)" \
      "$(jget "$OUT/$n.on.json" mean_lifetime_s)" "$(jget "$OUT/$n.on.json" position_rmse_px)"
  done
}

for s in $SCENARIOS; do run "$s" "$s" "$SEED"; done
TABLES=$(tables)
if [ "$PRINT_ONLY" = 1 ]; then
  echo "$TABLES"
  exit 0
fi
DOC=docs/quality.md
grep -q '<!-- quality-table:begin -->' "$DOC" || { echo "quality-table: no markers in $DOC" >&2; exit 1; }
TMP=$(mktemp)
awk -v tables="$TABLES" '
  /<!-- quality-table:begin -->/ { print; print tables; skip = 1; next }
  /<!-- quality-table:end -->/ { skip = 0 }
  !skip { print }' "$DOC" >"$TMP"
mv "$TMP" "$DOC"
echo "quality-table: updated $DOC (outputs under $OUT/)"
echo "$TABLES"
