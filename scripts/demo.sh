#!/usr/bin/env bash
# The README's main command. Installs the dependencies, builds, simulates a
# 60 s power-line inspection flight (DAVIS346, with ground truth), tracks it
# with and without hibernation, evaluates both against the ground truth,
# draws a frame, a 10 s video and the lifetime chart, and prints the
# figures and the output paths (under out/demo/).
#
#   scripts/demo.sh                 # seed 1
#   SEED=4 scripts/demo.sh          # another flight
#   SKIP_SETUP=1 PLTRACK=build-x/pltrack scripts/demo.sh   # already installed and built
set -euo pipefail
cd "$(dirname "$0")/.."
SEED=${SEED:-1}
OUT=${OUT:-out/demo}
if [ "${SKIP_SETUP:-0}" != 1 ]; then
  scripts/install-deps.sh
  scripts/build.sh
fi
P=${PLTRACK:-build/pltrack}
mkdir -p "$OUT"

echo
echo "== simulating powerline-flight (seed $SEED, 60 s, 346 x 260)"
"$P" simulate powerline-flight --seed "$SEED" --out "$OUT/flight.bin" --truth "$OUT/truth.csv" \
  --summary "$OUT/simulation.json"
for mode in hibernation no-hibernation; do
  flag=()
  [ "$mode" = no-hibernation ] && flag=(--no-hibernation)
  echo "== tracking ($mode)"
  "$P" track "$OUT/flight.bin" "${flag[@]}" --tracks "$OUT/tracks-$mode.csv" --summary "$OUT/track-$mode.json"
  "$P" evaluate --tracks "$OUT/tracks-$mode.csv" --truth "$OUT/truth.csv" --summary "$OUT/quality-$mode.json" >/dev/null
done

echo "== pictures: a frame, the first 10 s as video, the lifetime chart"
"$P" render "$OUT/flight.bin" --tracks "$OUT/tracks-hibernation.csv" --truth "$OUT/truth.csv" --at 5 \
  --out "$OUT/frame-5s.png" --quiet
"$P" render "$OUT/flight.bin" --tracks "$OUT/tracks-hibernation.csv" --to 10 --out "$OUT/flight-10s.mp4" --quiet
"$P" plot "$OUT/tracks-hibernation.csv" --out "$OUT/lifetimes.png" >/dev/null

jget() { grep -o "\"$2\": [-0-9.a-z]*" "$1" | head -1 | sed 's/.*: //'; }
on="$OUT/quality-hibernation.json"
off="$OUT/quality-no-hibernation.json"
echo
echo "== tracking quality against the ground truth (docs/quality.md defines each figure)"
printf '%-34s %14s %16s\n' "" "hibernation" "no hibernation"
for k in mean_lifetime_s median_lifetime_s mean_true_lifetime_s ids true_ids ids_per_true_line id_switches \
         coverage coverage_moving coverage_still spurious_fraction position_rmse_px angle_rmse_deg; do
  printf '%-34s %14s %16s\n' "$k" "$(jget "$on" "$k")" "$(jget "$off" "$k")"
done
awk -v a="$(jget "$on" mean_lifetime_s)" -v b="$(jget "$off" mean_lifetime_s)" \
    -v c="$(jget "$on" mean_true_lifetime_s)" -v d="$(jget "$off" mean_true_lifetime_s)" 'BEGIN {
  printf "\nmean lifetime with / without hibernation: %.1fx (all IDs), %.1fx (IDs on true lines); paper: 31.12 s / 2.97 s = 10.5x\n",
    (b > 0 ? a / b : 0), (d > 0 ? c / d : 0) }'
echo
echo "outputs:"
echo "  events        $OUT/flight.bin  ($(jget "$OUT/simulation.json" events) events; pltrack info $OUT/flight.bin)"
echo "  ground truth  $OUT/truth.csv"
echo "  pictures      $OUT/frame-5s.png, $OUT/flight-10s.mp4 (pltrack render), $OUT/lifetimes.png (pltrack plot)"
for mode in hibernation no-hibernation; do
  echo "  $mode: tracks $OUT/tracks-$mode.csv, tracker summary $OUT/track-$mode.json, quality $OUT/quality-$mode.json"
done
