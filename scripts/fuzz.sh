#!/usr/bin/env bash
# Builds the libFuzzer targets of every event reader (clang, ASan + UBSan)
# into build-fuzz/ and fuzzes each for SECONDS (default 60), or for N
# executions (--execs N: a campaign).
#   scripts/fuzz.sh [SECONDS] | --execs N [--keep]
#                                 targets: text binary evt2 evt3 aedat4 rosbag hdf5pipe open
#   FUZZ_TARGETS="hdf5" scripts/fuzz.sh 60    HDF5 files through the reader and
#                                 its helper process (not in the default list:
#                                 about 20 inputs a second, a process each)
#   FUZZ_TARGETS=hdf5lib scripts/fuzz.sh --execs N
#                                 a campaign of whole HDF5 files at thousands
#                                 a second: libhdf5 in the fuzzer's process
#                                 (UBSan only; fork mode, crashes of libhdf5
#                                 go on), then every input that crashed,
#                                 hung or exhausted libhdf5 read again
#                                 through the reader and its helper (ASan):
#                                 each must be a clean error. Run it alone
#                                 (it takes every core).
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

# The io library, instrumented for coverage (compiled once, in parallel):
# build_io DIR FLAGS fills objs with DIR's objects.
build_io() {
  local dir=$1 flags=$2 cmds=() src obj
  objs=()
  mkdir -p "$dir"
  for src in io/*.cpp; do
    # Without libhdf5 an HDF5 file gets the "built without HDF5" InputError.
    case "$src" in io/hdf5_reader.cpp | io/hdf5_local.cpp | io/hdf5_isolated.cpp | io/hdf5_writer.cpp)
      [ -n "$HDF5_LIBS" ] || continue ;;
    esac
    obj="$dir/$(basename "${src%.cpp}").o"
    objs+=("$obj")
    if [ ! -f "$obj" ] || [ "$src" -nt "$obj" ] || [ -n "$(find io -name '*.hpp' -newer "$obj")" ]; then
      rm -f "$obj"
      cmds+=("$CXX $flags -fsanitize=fuzzer-no-link -c $src -o $obj")
    fi
  done
  if [ ${#cmds[@]} -gt 0 ]; then
    printf '%s\n' "${cmds[@]}" | xargs -P "$(nproc)" -I{} sh -c '{}'
  fi
  for obj in "${objs[@]}"; do [ -f "$obj" ] || { echo "fuzz: failed to build $obj" >&2; exit 1; }; done
}
build_io "$B/obj" "$FLAGS"

declare -A FACTORY=([text]=open_text_reader [binary]=open_binary_reader [evt2]=open_evt2_reader
                    [evt3]=open_evt3_reader [aedat4]=open_aedat4_reader [rosbag]=open_rosbag_reader
                    [hdf5]=open_hdf5_reader [hdf5pipe]=open_hdf5_pipe_reader [open]=open_events)
declare -A DICT=([evt2]=fuzz/prophesee.dict [evt3]=fuzz/prophesee.dict [aedat4]=fuzz/aedat4.dict
                 [rosbag]=fuzz/rosbag.dict [hdf5pipe]=fuzz/hdf5pipe.dict)
TARGETS=()
# hdf5pipe: what the tracker's process runs for an HDF5 file (the reader's
# checks over the helper's records, io/hdf5_isolated.cpp), thousands of
# inputs a second; hdf5: whole HDF5 files, libhdf5 in the helper process.
# hdf5lib: whole HDF5 files, libhdf5 in the fuzzer's process (below).
FACTORY[hdf5lib]=open_hdf5_reader
for t in ${FUZZ_TARGETS:-text binary evt2 evt3 aedat4 rosbag hdf5pipe open}; do
  case "$t" in hdf5 | hdf5pipe | hdf5lib) [ -z "$HDF5_LIBS" ] && continue ;; esac  # no libhdf5 here
  TARGETS+=("$t")
done
build_target() {
  local t=$1
  if [ ! -x "$B/fuzz_$t" ] || [ -n "$(find fuzz io -newer "$B/fuzz_$t" -name '*.[ch]pp')" ]; then
    $CXX $FLAGS -fsanitize=fuzzer -DPLTRACK_FUZZ_READER="${FACTORY[$t]}" fuzz/fuzz_reader.cpp "${objs[@]}" $LIBS -o "$B/fuzz_$t"
  fi
}
for t in "${TARGETS[@]}"; do
  [ "$t" = hdf5lib ] || build_target "$t"
done
# The hdf5 target (whole files through the reader and its helper) also
# replays the kept HDF5 files in every run, and judges hdf5lib's finds.
if [ -n "$HDF5_LIBS" ]; then build_target hdf5; fi

# The HDF5 reader's helper process, where find_hdf5_helper() looks for it
# from build-fuzz/fuzz_hdf5 (not a fuzzer itself: a plain ASan program).
if [ -n "$HDF5_LIBS" ]; then
  helper="$B/libexec/pltrack/pltrack-hdf5-reader"
  if [ ! -x "$helper" ] || [ -n "$(find apps/hdf5_helper.cpp io -newer "$helper" -name '*.[ch]pp')" ]; then
    mkdir -p "$(dirname "$helper")"
    $CXX $FLAGS -fsanitize=fuzzer-no-link apps/hdf5_helper.cpp "${objs[@]}" $LIBS -o "$helper"
  fi
fi

# hdf5lib: optimised, UBSan only. libhdf5 (Debian's) is not instrumented
# either way, and ASan's allocator made it 8 times slower; the reader's own
# code has its ASan campaigns (hdf5pipe, hdf5).
if [[ " ${TARGETS[*]} " == *" hdf5lib "* ]]; then
  build_io "$B/obj-ubsan" "-std=c++20 -O2 -g -I. -Wall -Wextra -DPLTRACK_HAVE_HDF5 $HDF5_CFLAGS -fsanitize=undefined -fno-sanitize-recover=undefined"
  if [ ! -x "$B/fuzz_hdf5lib" ] || [ -n "$(find fuzz io -newer "$B/fuzz_hdf5lib" -name '*.[ch]pp')" ]; then
    $CXX -std=c++20 -O2 -g -I. -Wall -Wextra -DPLTRACK_HAVE_HDF5 $HDF5_CFLAGS -fsanitize=fuzzer,undefined \
      -fno-sanitize-recover=undefined -DPLTRACK_FUZZ_READER=open_hdf5_reader fuzz/fuzz_reader.cpp "${objs[@]}" $LIBS \
      -o "$B/fuzz_hdf5lib"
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

# ASan options for the HDF5 reader's helper under ASan (it inherits them):
# libhdf5 asks for absurd sizes on malformed metadata and copes with null,
# as the real malloc gives (and as the helper's 4 GiB address-space bound
# gives outside ASan, which cannot take that bound); its leaks are its own.
HDF5_ASAN=allocator_may_return_null=1:detect_leaks=0:max_allocation_size_mb=2048:soft_rss_limit_mb=3072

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
    env=(ASAN_OPTIONS="$HDF5_ASAN")
  fi
  local limit=(-max_total_time="$SECONDS_PER_TARGET") kept=()
  [ -n "$EXECS" ] && limit=(-runs="$EXECS")
  [ -d "fuzz/corpus/$t" ] && kept=("fuzz/corpus/$t")
  [ "$t" = hdf5 ] && [ -d fuzz/libhdf5-crashes ] && kept+=(fuzz/libhdf5-crashes)
  env "${env[@]}" "$B/fuzz_$t" "$B/corpus/$t" "${kept[@]}" "$B/seeds/$t" "${dict[@]}" "${limit[@]}" -timeout=10 \
    -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 -artifact_prefix="$B/crashes/$t-" >"$B/fuzz_$t.log" 2>&1 || rc=$?
  echo "$rc" >"$B/fuzz_$t.rc"
}
# hdf5lib: libFuzzer's fork mode (a process per job of a few hundred
# inputs; a crash of libhdf5 ends that job only, the campaign goes on), in
# rounds until EXECS executions (or SECONDS), on every core. Its inputs are
# whole HDF5 files like the hdf5 target's: the same seeds and kept corpus.
# Then the judge: every input that crashed libhdf5, ran it out of memory or
# hung it goes through the reader and its helper (fuzz_hdf5, ASan), where
# each must end in an InputError naming the file: a crash, a sanitizer
# report or a broken contract there fails the target.
run_hdf5lib() {
  local t=hdf5lib log="$B/fuzz_hdf5lib.log" total=0 round=0 rc=0 kept=() left n
  local found="$B/crashes/hdf5lib"
  rm -rf "$found"
  mkdir -p "$B/corpus/$t" "$found"
  [ -d fuzz/corpus/hdf5 ] && kept=(fuzz/corpus/hdf5)
  : >"$log"
  while :; do
    round=$((round + 1))
    left=$SECONDS_PER_TARGET
    if [ -n "$EXECS" ]; then
      # Rounds of 10 minutes; the last one sized by the rate so far.
      left=600
      if [ "$total" -gt 0 ]; then
        left=$(((EXECS - total) * 600 * (round - 1) / total + 30))
        [ "$left" -gt 600 ] && left=600
      fi
    fi
    PLTRACK_HDF5_HELPER=in-process PLTRACK_FUZZ_ONE_READ=1 ASAN_OPTIONS=detect_leaks=0 \
      "$B/fuzz_hdf5lib" -fork="$JOBS" -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 \
      "$B/corpus/$t" "${kept[@]}" "$B/seeds/hdf5" -max_total_time="$left" -timeout=10 -rss_limit_mb=2048 \
      -max_len=16384 -artifact_prefix="$found/" >"$B/fuzz_hdf5lib.round.log" 2>&1 || true
    cat "$B/fuzz_hdf5lib.round.log" >>"$log"
    # The last progress line's count: executions of the round so far.
    n=$(grep -oE '^#[0-9]+: cov' "$B/fuzz_hdf5lib.round.log" | tail -1 | grep -oE '[0-9]+' || echo 0)
    total=$((total + n))
    echo "hdf5lib round $round: $n executions, $total in all" >>"$log"
    { [ -z "$EXECS" ] || [ "$total" -ge "$EXECS" ]; } && break
  done
  local inputs=("$found"/*)
  [ -e "${inputs[0]}" ] || inputs=()
  # One process per input, JOBS at a time, each with 5 minutes: some of
  # these files have libhdf5 allocate gigabytes for seconds (under the
  # helper's bound) before it gives up.
  : >"$B/judge_hdf5lib.log"
  if [ ${#inputs[@]} -gt 0 ]; then
    printf '%s\n' "${inputs[@]}" | ASAN_OPTIONS="$HDF5_ASAN" xargs -P "$JOBS" -I{} sh -c \
      'out=$("$0" -detect_leaks=0 -timeout=300 -rss_limit_mb=4096 "{}" 2>&1) || { printf "%s\n%s\n" "FAILED: {}" "$out"; exit 1; }' \
      "$B/fuzz_hdf5" >>"$B/judge_hdf5lib.log" 2>&1 || rc=1
  fi
  {
    echo "stat::number_of_executed_units: $total"
    echo "hdf5lib: ${#inputs[@]} inputs crashed, hung or exhausted libhdf5 in the fuzzer's process:" \
      "crash $(ls "$found" | grep -c '^crash-' || true), out of memory $(ls "$found" | grep -c '^oom-' || true)," \
      "timeout $(ls "$found" | grep -c '^timeout-' || true); through the reader and its helper:" \
      "$([ "$rc" = 0 ] && echo "every one a clean error" || echo "FAILED, see $B/judge_hdf5lib.log")"
  } >>"$log"
  echo "$rc" >"$B/fuzz_$t.rc"
}

for t in "${TARGETS[@]}"; do
  if [ "$t" = hdf5lib ]; then
    wait
    run_hdf5lib
    continue
  fi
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
  if [ "$t" = hdf5lib ]; then summary+="$(grep '^hdf5lib: ' "$log" | tail -1)"$'\n'; fi
done
# The kept whole HDF5 files (fuzz/corpus/hdf5, hdf5lib's corpus, and
# fuzz/libhdf5-crashes), read through the reader and its helper in every
# run, CI's included, when the hdf5 target (which starts with them) is not.
kept_h5=()
if [ -n "$HDF5_LIBS" ] && [[ " ${TARGETS[*]} " != *" hdf5 "* ]]; then
  mapfile -t kept_h5 < <(find fuzz/corpus/hdf5 fuzz/libhdf5-crashes -type f 2>/dev/null | sort)
fi
if [ ${#kept_h5[@]} -gt 0 ]; then
  if ASAN_OPTIONS="$HDF5_ASAN" "$B/fuzz_hdf5" -detect_leaks=0 -timeout=300 \
    -rss_limit_mb=4096 "${kept_h5[@]}" >"$B/replay_hdf5.log" 2>&1; then
    summary+="hdf5    replay: ${#kept_h5[@]} kept files (of which $(find fuzz/libhdf5-crashes -type f 2>/dev/null | wc -l) crash libhdf5) through the reader and its helper, each read or refused cleanly"$'\n'
  else
    failed=1
    summary+="hdf5    replay FAILED: see $B/replay_hdf5.log"$'\n'
    grep -E "ERROR|SUMMARY|contract|Running" "$B/replay_hdf5.log" | tail -5 >&2 || true
  fi
fi
per="${SECONDS_PER_TARGET}s"
[ -n "$EXECS" ] && per="$EXECS executions"
printf 'fuzz summary (%s per target):\n%s' "$per" "$summary"
if [ "$KEEP" = 1 ] && [ "$failed" = 0 ]; then
  for t in "${TARGETS[@]}"; do
    new="$B/kept-$t" dir=$t seeds="$B/seeds/$t" env=()
    # hdf5lib keeps whole HDF5 files, with the hdf5 target's.
    if [ "$t" = hdf5lib ]; then dir=hdf5 seeds="$B/seeds/hdf5" env=(PLTRACK_HDF5_HELPER=in-process); fi
    rm -rf "$new"
    mkdir -p "$new" "fuzz/corpus/$dir"
    # shellcheck disable=SC2046
    env "${env[@]}" "$B/fuzz_$t" -merge=1 $( [ "$t" = hdf5 ] || [ "$t" = hdf5lib ] && echo -detect_leaks=0 ) "$new" \
      "fuzz/corpus/$dir" "$B/corpus/$t" "$seeds" >"$B/merge_$t.log" 2>&1
    # Inputs that crashed libhdf5 are kept apart, in fuzz/libhdf5-crashes
    # (the 16 smallest, old and new): not fuzzing input for hdf5lib (they
    # crash it), but read through the reader and its helper in every run
    # and by the test Hdf5Helper.FilesThatCrashLibhdf5AreErrorsNamingTheFile.
    if [ "$t" = hdf5lib ]; then
      mkdir -p fuzz/libhdf5-crashes "$B/kept-crashes"
      cp "$B"/crashes/hdf5lib/crash-* fuzz/libhdf5-crashes/crash-* "$B/kept-crashes/" 2>/dev/null || true
      rm -f fuzz/libhdf5-crashes/crash-*
      for f in $(ls -S -r "$B/kept-crashes" | head -16); do cp "$B/kept-crashes/$f" fuzz/libhdf5-crashes/; done
      rm -rf "$B/kept-crashes"
      echo "kept libhdf5 crashes: $(ls fuzz/libhdf5-crashes | wc -l) files, $(du -sk fuzz/libhdf5-crashes | cut -f1) KB"
    fi
    rm -rf "fuzz/corpus/$dir"
    mv "$new" "fuzz/corpus/$dir"
    echo "kept corpus $dir: $(ls "fuzz/corpus/$dir" | wc -l) files, $(du -sk "fuzz/corpus/$dir" | cut -f1) KB"
  done
fi
exit $failed
