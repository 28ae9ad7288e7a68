#!/usr/bin/env bash
# Regenerates the preset comparison of docs/quality.md: every scenario at
# its defaults, seeds 1..SEEDS, simulated once and tracked with each preset
# (`--preset paper`, the spec; `--preset robust`); power-line flights also
# without hibernation (the lifetime ratio). Prints mean and worst over the
# seeds and rewrites the part of docs/quality.md between the
# "quality-presets" markers.
#
#   scripts/quality-presets.sh            # seeds 1-10, writes docs/quality.md
#   scripts/quality-presets.sh --print    # only prints the table
#   SEEDS=3 SCENARIOS="reversal rope-yaw" JOBS=2 scripts/quality-presets.sh --print
#   PRESETS=robust scripts/quality-presets.sh --print && scripts/quality-presets.sh --table
#                                         # re-runs one preset, then tabulates both
#                                         # (--table: from the evaluations under $OUT,
#                                         # into docs/quality.md as without it)
#   SCENARIOS="hover hover+cable_width_px=9" scripts/quality-presets.sh --print
#                                         # a variant: the scenario's parameters
#                                         # after "+" (simulate --set each)
#   FIRST_SEED=11 MARK=quality-held-out scripts/quality-presets.sh
#                                         # seeds 11-20 (never used for choosing a
#                                         # parameter) into the "quality-held-out" table
#
# Everything is deterministic: the same code gives the same table.
set -euo pipefail
cd "$(dirname "$0")/.."
PLTRACK=${PLTRACK:-build/pltrack}
OUT=${OUT:-out/presets}
SEEDS=${SEEDS:-10}            # how many seeds
FIRST_SEED=${FIRST_SEED:-1}   # from this one on
MARK=${MARK:-quality-presets}  # the table goes between "<!-- $MARK:begin -->" and "<!-- $MARK:end -->"
seeds() { seq "$FIRST_SEED" $((FIRST_SEED + SEEDS - 1)); }
JOBS=${JOBS:-2}
PRESETS=${PRESETS:-paper robust}
SCENARIOS=${SCENARIOS:-powerline-flight rope-yaw parallel-pass texture-clutter dense-64 reversal fast-turn
  hover hover+cable_width_px=2 hover+cable_width_px=5 hover+cable_width_px=9 hover+texture_rows=0.5}
PRINT_ONLY=0
TABLE_ONLY=0
[ "${1:-}" = "--print" ] && PRINT_ONLY=1
[ "${1:-}" = "--table" ] && TABLE_ONLY=1  # only tabulates the evaluations already under $OUT
[ -x "$PLTRACK" ] || { echo "quality-presets: $PLTRACK not found (run scripts/build.sh or set PLTRACK)" >&2; exit 1; }
mkdir -p "$OUT"
export PLTRACK OUT PRESETS

# One (scenario, seed): simulate, track with every preset (power-line flight
# also without hibernation), evaluate.
one() {
  local s=$1 seed=$2 b="$OUT/$1.$2" sets=()
  local IFS=+
  read -r -a parts <<<"$s"
  unset IFS
  for kv in "${parts[@]:1}"; do sets+=(--set "$kv"); done
  "$PLTRACK" simulate "${parts[0]}" "${sets[@]}" --seed "$seed" --out "$b.bin" --truth "$b.truth.csv" --quiet
  for p in $PRESETS; do
    "$PLTRACK" track "$b.bin" --preset "$p" --tracks "$b.$p.csv" --quiet
    "$PLTRACK" evaluate --tracks "$b.$p.csv" --truth "$b.truth.csv" > "$b.$p.json"
    if [ "$s" = powerline-flight ]; then
      "$PLTRACK" track "$b.bin" --preset "$p" --no-hibernation --tracks "$b.$p.off.csv" --quiet
      "$PLTRACK" evaluate --tracks "$b.$p.off.csv" --truth "$b.truth.csv" > "$b.$p.off.json"
    fi
  done
  rm -f "$b.bin"  # the largest file; the table needs only the evaluations
}
export -f one

if [ "$TABLE_ONLY" = 0 ]; then
  for s in $SCENARIOS; do
    for seed in $(seeds); do echo "$s $seed"; done
  done | xargs -P "$JOBS" -n 2 bash -c 'one "$0" "$1"'
fi

jget() { grep -o "\"$2\": [-0-9.a-z]*" "$1" | head -1 | sed 's/.*: //'; }

# stat KEY PRESET SCENARIO MODE: "mean (worst)" over the seeds; MODE min or
# max says which end is the worst.
stat() {
  local key=$1 p=$2 s=$3 mode=$4
  for seed in $(seeds); do jget "$OUT/$s.$seed.$p.json" "$key"; done |
    awk -v mode="$mode" -v fmt="$5" '{ v = $1 + 0; sum += v; n++; if (n == 1 || (mode == "max" ? v > w : v < w)) w = v }
      END { printf fmt " (" fmt ")", sum / n, w }'
}

# Lifetime ratio with / without hibernation, per seed; mean (worst = min).
ratio() {
  local p=$1
  for seed in $(seeds); do
    echo "$(jget "$OUT/powerline-flight.$seed.$p.json" mean_lifetime_s) $(jget "$OUT/powerline-flight.$seed.$p.off.json" mean_lifetime_s)"
  done | awk '{ r = $2 > 0 ? $1 / $2 : 0; sum += r; n++; if (n == 1 || r < w) w = r } END { printf "%.1fx (%.1fx)", sum / n, w }'
}

table() {
  echo "Every scenario at its defaults, seeds $FIRST_SEED-$((FIRST_SEED + SEEDS - 1)), reference backend; each cell: mean over the"
  echo "seeds (worst seed). IDs / line: distinct IDs per true line (on \`reversal\`: per edge;"
  echo "on \`hover\`: per edge of a cable 4 px wide or more, per cable of a thinner one);"
  echo "life: mean lifetime of all IDs; ratio (powerline-flight): mean lifetime with / without"
  echo "hibernation."
  echo
  echo "| scenario | preset | coverage | spurious | IDs / line | pos. RMSE px | angle RMSE deg | life s | ratio |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for s in $SCENARIOS; do
    for p in $PRESETS; do
      local r=""
      [ "$s" = powerline-flight ] && r=$(ratio "$p")
      printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$s" "$p" \
        "$(stat coverage "$p" "$s" min %.3f)" "$(stat spurious_fraction "$p" "$s" max %.3f)" \
        "$(stat ids_per_true_line "$p" "$s" max %.2f)" "$(stat position_rmse_px "$p" "$s" max %.2f)" \
        "$(stat angle_rmse_deg "$p" "$s" max %.2f)" "$(stat mean_lifetime_s "$p" "$s" min %.2f)" "$r"
    done
  done
}

if [ "$PRINT_ONLY" = 1 ]; then
  table
  exit 0
fi
doc=docs/quality.md
t=$(mktemp)
table > "$t"
grep -q "<!-- $MARK:begin -->" "$doc" || { echo "quality-presets: no <!-- $MARK:begin --> marker in $doc" >&2; rm -f "$t"; exit 1; }
awk -v tf="$t" -v b="<!-- $MARK:begin -->" -v e="<!-- $MARK:end -->" '
  $0 == b { print; while ((getline l < tf) > 0) print l; skip = 1; next }
  $0 == e { skip = 0 }
  !skip { print }' "$doc" > "$doc.new"
mv "$doc.new" "$doc"
rm -f "$t"
echo "quality-presets: rewrote the table in $doc"
