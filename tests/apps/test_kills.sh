#!/usr/bin/env bash
# Crash-safe outputs without litter: 50 kill -9 at random moments of
# `track`, `convert`, `render` and `batch`. After each kill every output is
# the old file, untouched, or the new one, complete; after the next normal
# run no temporary file is left anywhere.
#   test_kills.sh PLTRACK
set -euo pipefail
cli=$(realpath "$1")
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$cli" simulate powerline-flight --seed 3 --duration 6 --quiet --out "$t/in.bin"
mkdir -p "$t/rec"
cp "$t/in.bin" "$t/rec/a.bin"
cp "$t/in.bin" "$t/rec/b.bin"

# name|outputs (relative to the run's folder)|the command (run in that folder)
cases=(
  "track|t.csv l.csv s.json|track $t/in.bin --quiet --backend reference --tracks t.csv --labels l.csv --summary s.json"
  "convert-h5|out.h5|convert $t/in.bin out.h5 --quiet"
  "convert-txt|out.txt|convert $t/in.bin out.txt --quiet"
  "render-png|frame.png|render $t/in.bin --quiet --at 2 --out frame.png"
  "render-gif|anim.gif|render $t/in.bin --quiet --from 0.5 --to 1.5 --fps 20 --out anim.gif"
  "batch|o/a.bin.tracks.csv o/a.bin.summary.json o/b.bin.tracks.csv o/summary.csv|batch $t/rec --out o --quiet --backend reference --force --jobs 1"
)
kills=0
RANDOM=7
for c in "${cases[@]}"; do
  IFS='|' read -r name outputs cmd <<<"$c"
  ref="$t/ref-$name"
  mkdir -p "$ref"
  start=$(date +%s%N)
  # shellcheck disable=SC2086
  (cd "$ref" && "$cli" $cmd)
  ms=$(( ($(date +%s%N) - start) / 1000000 + 20 ))
  for _ in $(seq 9); do
    run="$t/run-$name"
    rm -rf "$run"
    mkdir -p "$run/o"
    for o in $outputs; do echo "OLD $o" > "$run/$o"; done
    # shellcheck disable=SC2086
    (cd "$run" && exec "$cli" $cmd) &
    pid=$!
    sleep "$(awk -v r="$RANDOM" -v ms="$ms" 'BEGIN {printf "%.3f", (r % ms) / 1000}')"
    kill -9 "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    kills=$((kills + 1))
    for o in $outputs; do
      echo "OLD $o" | cmp -s - "$run/$o" && continue
      # A new output: complete, as the full run's (the summaries differ in their timing).
      case "$o" in
        *.json) grep -q '"events_per_s"' "$run/$o" || fail "$name: $o is neither the old file nor a complete new one" ;;
        *.h5)  # HDF5 files hold creation times: the same events, not the same bytes
          [ "$("$cli" info "$run/$o" | sed 's/"file": "[^"]*"//')" = "$("$cli" info "$ref/$o" | sed 's/"file": "[^"]*"//')" ] ||
            fail "$name: $o is neither the old file nor a complete new one" ;;
        o/summary.csv) [ "$(wc -l < "$run/$o")" = 3 ] || fail "$name: $o incomplete" ;;
        *) cmp -s "$run/$o" "$ref/$o" || fail "$name: $o is neither the old file nor the complete new one" ;;
      esac
    done
    # The next normal run takes away what the killed one left.
    # shellcheck disable=SC2086
    (cd "$run" && "$cli" $cmd >/dev/null 2>&1) || true
    left=$(find "$run" -name '*.tmp-*')
    [ -z "$left" ] || fail "$name: temporary files left after the next run: $left"
  done
done
[ "$kills" -ge 50 ] || fail "only $kills kills"
echo "kills: $kills, every output old or complete, no temporary file left"
