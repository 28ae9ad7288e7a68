#!/usr/bin/env bash
# Builds the libFuzzer targets of every event reader (clang, ASan + UBSan)
# into build-fuzz/ and fuzzes each for SECONDS (default 60).
#   scripts/fuzz.sh [SECONDS]     targets: text binary evt2 evt3 aedat4 open
# The corpus grows in build-fuzz/corpus/<target> (seeded from tiny
# hand-made files, fuzz/make_seeds.cpp); crashing inputs land in
# build-fuzz/crashes/. Exits non-zero if any target finds a crash.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET="${1:-60}"
CXX="${FUZZ_CXX:-$(command -v clang++-14 || command -v clang++ || true)}"
if [ -z "$CXX" ]; then
  echo "fuzz: clang++ not found (scripts/install-deps.sh installs clang-14)" >&2
  exit 1
fi
B=build-fuzz
mkdir -p "$B/obj" "$B/crashes" "$B/corpus"
SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
FLAGS="-std=c++20 -O1 -g -I. -Wall -Wextra $SAN"
LIBS="-llz4 -lzstd"

# The io library, instrumented for coverage (compiled once, in parallel).
objs=()
cmds=()
for src in io/*.cpp; do
  # Without PLTRACK_HAVE_HDF5 an HDF5 file gets the "built without HDF5"
  # InputError: libhdf5 itself (not instrumented) is not what is fuzzed here.
  case "$src" in io/hdf5_reader.cpp | io/hdf5_writer.cpp) continue ;; esac
  obj="$B/obj/$(basename "${src%.cpp}").o"
  objs+=("$obj")
  if [ ! -f "$obj" ] || [ "$src" -nt "$obj" ] || [ -n "$(find io -name '*.hpp' -newer "$obj")" ]; then
    rm -f "$obj"
    cmds+=("$CXX $FLAGS -fsanitize=fuzzer-no-link -c $src -o $obj")
  fi
done
if [ ${#cmds[@]} -gt 0 ]; then
  printf '%s\n' "${cmds[@]}" | xargs -P "$(nproc)" -I{} sh -c '{}'
fi
for o in "${objs[@]}"; do [ -f "$o" ] || { echo "fuzz: failed to build $o" >&2; exit 1; }; done

declare -A FACTORY=([text]=open_text_reader [binary]=open_binary_reader [evt2]=open_evt2_reader
                    [evt3]=open_evt3_reader [aedat4]=open_aedat4_reader [open]=open_events)
declare -A DICT=([evt2]=fuzz/prophesee.dict [evt3]=fuzz/prophesee.dict [aedat4]=fuzz/aedat4.dict)
TARGETS=(text binary evt2 evt3 aedat4 open)
for t in "${TARGETS[@]}"; do
  if [ ! -x "$B/fuzz_$t" ] || [ -n "$(find fuzz io -newer "$B/fuzz_$t" -name '*.[ch]pp')" ]; then
    $CXX $FLAGS -fsanitize=fuzzer -DPLTRACK_FUZZ_READER="${FACTORY[$t]}" fuzz/fuzz_reader.cpp "${objs[@]}" $LIBS -o "$B/fuzz_$t"
  fi
done

# Seeds: tiny hand-made files (never copies of the shared recordings).
$CXX -std=c++20 -O1 -I. fuzz/make_seeds.cpp $LIBS -o "$B/make_seeds"
rm -rf "$B/seeds"
"$B/make_seeds" "$B/seeds"

# One target per core at a time (FUZZ_JOBS overrides).
JOBS="${FUZZ_JOBS:-$(nproc)}"
run_target() {
  local t=$1 dict=() rc=0
  mkdir -p "$B/corpus/$t"
  [ -n "${DICT[$t]:-}" ] && dict=(-dict="${DICT[$t]}")
  "$B/fuzz_$t" "$B/corpus/$t" "$B/seeds/$t" "${dict[@]}" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 \
    -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 -artifact_prefix="$B/crashes/$t-" >"$B/fuzz_$t.log" 2>&1 || rc=$?
  echo "$rc" >"$B/fuzz_$t.rc"
}
for t in "${TARGETS[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do sleep 1; done
  run_target "$t" &
done
wait

failed=0
summary=""
for t in "${TARGETS[@]}"; do
  log="$B/fuzz_$t.log"
  rc=$(cat "$B/fuzz_$t.rc" 2>/dev/null || echo 99)
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo "?")
  if [ "$rc" -ne 0 ]; then
    failed=1
    summary+=$(printf '%-7s CRASH (rc %d) after %s runs: see %s and %s' "$t" "$rc" "$runs" "$log" "$B/crashes/")$'\n'
    grep -E "ERROR|SUMMARY|contract|Test unit written" "$log" | head -5 >&2 || true
  else
    summary+=$(printf '%-7s ok: %s runs in %ss, coverage %s edges, corpus %s files' "$t" "$runs" "$SECONDS_PER_TARGET" "$cov" \
      "$(ls "$B/corpus/$t" | wc -l)")$'\n'
  fi
done
printf 'fuzz summary (%ss per target):\n%s' "$SECONDS_PER_TARGET" "$summary"
exit $failed
