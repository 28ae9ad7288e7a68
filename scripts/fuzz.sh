#!/usr/bin/env bash
# Builds the libFuzzer targets of every event reader (clang, ASan + UBSan)
# into build-fuzz/ and fuzzes each for SECONDS (default 60), or for N
# executions (--execs N: a campaign).
#   scripts/fuzz.sh [SECONDS] | --execs N [--keep]
#                                 targets: text binary evt2 evt3 aedat4 rosbag hdf5pipe open
#   FUZZ_TARGETS="hdf5" scripts/fuzz.sh 60    HDF5 files through the reader and
#                                 its helper process (not in the default list:
#                                 about 20 inputs a second, a process each)
#   PLTRACK_HDF5_HELPER=in-process FUZZ_TARGETS=hdf5 scripts/fuzz.sh 60
#                                 libhdf5 itself, in the fuzzer's process
#                                 (it crashes: docs/formats.md)
# Each target first replays the kept corpus, fuzz/corpus/<target> (every
# run: CI replays it under ASan + UBSan before its new fuzzing), with the
# seeds (tiny hand-made files, fuzz/make_seeds.cpp); new inputs go to
# build-fuzz/corpus/<target>, crashing ones to build-fuzz/crashes/.
# --keep merges what the run found into fuzz/corpus/<target>, minimised
# (libFuzzer -merge=1: only inputs that add coverage), for a commit.
# Exits non-zero if any target finds a crash.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=60 EXECS="" KEEP=0
while [ $# -gt 0 ]; do
  case "$1" in
    --execs) EXECS="$2"; shift 2 ;;
    --keep) KEEP=1; shift ;;
    *) SECONDS_PER_TARGET="$1"; shift ;;
  esac
done
CXX="${FUZZ_CXX:-$(command -v clang++-14 || command -v clang++ || true)}"
if [ -z "$CXX" ]; then
  echo "fuzz: clang++ not found (scripts/install-deps.sh installs clang-14)" >&2
  exit 1
fi
B=build-fuzz
mkdir -p "$B/obj" "$B/crashes" "$B/corpus"
SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
FLAGS="-std=c++20 -O1 -g -I. -Wall -Wextra $SAN"
LIBS="-llz4 -lzstd -lbz2"
# HDF5 through the project's reader (io/hdf5_reader.cpp, instrumented),
# which runs libhdf5 in its helper process (io/hdf5_isolated.cpp; built
# below, instrumented as well). libhdf5 itself is Debian's, not
# instrumented: its crashes end the helper, and the reader must turn them
# into an InputError.
HDF5_CFLAGS=$(pkg-config --cflags hdf5 2>/dev/null || true)
HDF5_LIBS=$(pkg-config --libs hdf5 2>/dev/null || true)
if [ -n "$HDF5_LIBS" ]; then
  FLAGS="$FLAGS -DPLTRACK_HAVE_HDF5 $HDF5_CFLAGS"
  LIBS="$LIBS $HDF5_LIBS"
fi

# The io library, instrumented for coverage (compiled once, in parallel).
objs=()
cmds=()
for src in io/*.cpp; do
  # Without libhdf5 an HDF5 file gets the "built without HDF5" InputError.
  case "$src" in io/hdf5_reader.cpp | io/hdf5_local.cpp | io/hdf5_isolated.cpp | io/hdf5_writer.cpp)
    [ -n "$HDF5_LIBS" ] || continue ;;
  esac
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
                    [evt3]=open_evt3_reader [aedat4]=open_aedat4_reader [rosbag]=open_rosbag_reader
                    [hdf5]=open_hdf5_reader [hdf5pipe]=open_hdf5_pipe_reader [open]=open_events)
declare -A DICT=([evt2]=fuzz/prophesee.dict [evt3]=fuzz/prophesee.dict [aedat4]=fuzz/aedat4.dict
                 [rosbag]=fuzz/rosbag.dict [hdf5pipe]=fuzz/hdf5pipe.dict)
TARGETS=()
# hdf5pipe: what the tracker's process runs for an HDF5 file (the reader's
# checks over the helper's records, io/hdf5_isolated.cpp), thousands of
# inputs a second; hdf5: whole HDF5 files, libhdf5 in the helper process.
for t in ${FUZZ_TARGETS:-text binary evt2 evt3 aedat4 rosbag hdf5pipe open}; do
  case "$t" in hdf5 | hdf5pipe) [ -z "$HDF5_LIBS" ] && continue ;; esac  # no libhdf5 here
  TARGETS+=("$t")
done
for t in "${TARGETS[@]}"; do
  if [ ! -x "$B/fuzz_$t" ] || [ -n "$(find fuzz io -newer "$B/fuzz_$t" -name '*.[ch]pp')" ]; then
    $CXX $FLAGS -fsanitize=fuzzer -DPLTRACK_FUZZ_READER="${FACTORY[$t]}" fuzz/fuzz_reader.cpp "${objs[@]}" $LIBS -o "$B/fuzz_$t"
  fi
done

# The HDF5 reader's helper process, where find_hdf5_helper() looks for it
# from build-fuzz/fuzz_hdf5 (not a fuzzer itself: a plain ASan program).
if [ -n "$HDF5_LIBS" ]; then
  helper="$B/libexec/pltrack/pltrack-hdf5-reader"
  if [ ! -x "$helper" ] || [ -n "$(find apps/hdf5_helper.cpp io -newer "$helper" -name '*.[ch]pp')" ]; then
    mkdir -p "$(dirname "$helper")"
    $CXX $FLAGS -fsanitize=fuzzer-no-link apps/hdf5_helper.cpp "${objs[@]}" $LIBS -o "$helper"
  fi
fi

# Seeds: tiny hand-made files (never copies of the shared recordings).
$CXX -std=c++20 -O1 -I. fuzz/make_seeds.cpp $LIBS -o "$B/make_seeds"
rm -rf "$B/seeds"
"$B/make_seeds" "$B/seeds"
# HDF5 seeds in the DSEC layout, small (h5py, for /usr/bin/python3).
if [ -n "$HDF5_LIBS" ]; then
  mkdir -p "$B/seeds/hdf5"
  /usr/bin/python3 - "$B/seeds/hdf5" <<'PY' || echo "fuzz: no HDF5 seeds (python3-h5py missing?)" >&2
import sys, numpy as np, h5py
d = sys.argv[1]
def write(name, t, x, y, p, offset=0, ms=True, attrs=True):
    with h5py.File(f"{d}/{name}", "w") as f:
        g = f.create_group("events")
        g["t"] = np.asarray(t, np.uint32); g["x"] = np.asarray(x, np.uint16)
        g["y"] = np.asarray(y, np.uint16); g["p"] = np.asarray(p, np.uint8)
        f["t_offset"] = np.int64(offset)
        if ms:
            f["ms_to_idx"] = np.searchsorted(np.asarray(t), np.arange(0, (max(t) // 1000 + 2) * 1000, 1000)).astype(np.uint64)
        if attrs:
            f.attrs["width"] = 640; f.attrs["height"] = 480
write("basic.h5", [0, 5, 1000, 2500], [1, 639, 3, 4], [2, 479, 5, 6], [1, 0, 1, 0], offset=1000)
write("bare.h5", [10, 20], [1, 2], [3, 4], [0, 1], ms=False, attrs=False)
PY
  # hdf5pipe: what the helper writes for those seeds, and for a file it refuses.
  mkdir -p "$B/seeds/hdf5pipe"
  for f in "$B"/seeds/hdf5/*.h5; do "$helper" "$f" >"$B/seeds/hdf5pipe/$(basename "$f" .h5).rec"; done
  printf 'not an HDF5 file' >"$B/seeds/hdf5pipe/refused.h5"
  "$helper" "$B/seeds/hdf5pipe/refused.h5" >"$B/seeds/hdf5pipe/refused.rec"
  rm "$B/seeds/hdf5pipe/refused.h5"
fi

# One target per core at a time (FUZZ_JOBS overrides).
JOBS="${FUZZ_JOBS:-$(nproc)}"
run_target() {
  local t=$1 dict=() rc=0
  mkdir -p "$B/corpus/$t"
  [ -n "${DICT[$t]:-}" ] && dict=(-dict="${DICT[$t]}")
  # libhdf5 leaks on many malformed files (its own allocations, not ours):
  # leaks are not reported for that target (nor in its helper process);
  # crashes and our errors are. It also asks malloc for absurd sizes
  # (petabytes) from malformed metadata and copes when it gets null, as the
  # real malloc gives: so does ASan here.
  local env=()
  if [ "$t" = hdf5 ]; then
    dict+=(-detect_leaks=0)
    env=(ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=0)
  fi
  local limit=(-max_total_time="$SECONDS_PER_TARGET") kept=()
  [ -n "$EXECS" ] && limit=(-runs="$EXECS")
  [ -d "fuzz/corpus/$t" ] && kept=("fuzz/corpus/$t")
  env "${env[@]}" "$B/fuzz_$t" "$B/corpus/$t" "${kept[@]}" "$B/seeds/$t" "${dict[@]}" "${limit[@]}" -timeout=10 \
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
    summary+=$(printf '%-7s ok: %s runs, coverage %s edges, corpus %s files' "$t" "$runs" "$cov" \
      "$(ls "$B/corpus/$t" | wc -l)")$'\n'
  fi
done
per="${SECONDS_PER_TARGET}s"
[ -n "$EXECS" ] && per="$EXECS executions"
printf 'fuzz summary (%s per target):\n%s' "$per" "$summary"
if [ "$KEEP" = 1 ] && [ "$failed" = 0 ]; then
  for t in "${TARGETS[@]}"; do
    new="$B/kept-$t"
    rm -rf "$new"
    mkdir -p "$new" "fuzz/corpus/$t"
    # shellcheck disable=SC2046
    "$B/fuzz_$t" -merge=1 $( [ "$t" = hdf5 ] && echo -detect_leaks=0 ) "$new" "fuzz/corpus/$t" "$B/corpus/$t" "$B/seeds/$t" \
      >"$B/merge_$t.log" 2>&1
    rm -rf "fuzz/corpus/$t"
    mv "$new" "fuzz/corpus/$t"
    echo "kept corpus $t: $(ls "fuzz/corpus/$t" | wc -l) files, $(du -sk "fuzz/corpus/$t" | cut -f1) KB"
  done
fi
exit $failed
