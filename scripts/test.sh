#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine and runs the whole test
# suite, in stages, each under a header:
#   1. install the packages, build (Release, warnings are errors)
#   2. ctest
#   3. aarch64: the cross build, its suite under qemu and the
#      cross-architecture identity test (scripts/test-aarch64.sh; x86-64
#      hosts only; skipped with PLTRACK_QUICK=1 or PLTRACK_AARCH64=0)
#   4. the same suite under ASan + UBSan          (skipped with PLTRACK_QUICK=1)
#   5. the tbb backend's threaded tests under ThreadSanitizer (skipped with
#      PLTRACK_QUICK=1 or without oneTBB)
#   6. a short fuzzing run of every event reader  (skipped with PLTRACK_QUICK=1;
#      PLTRACK_FUZZ_SECONDS sets the time per target, default 30)
# Every stage runs even when an earlier test stage failed; the last line
# counts the tests of all stages ("total: N passed, N failed") and the exit
# code is non-zero if anything failed.
set -uo pipefail
cd "$(dirname "$0")/.."

LOGS=build/test-logs
passed=0
failed=0

header() { printf '\n==== test.sh: %s ====\n' "$1"; }

finish() {
  printf '\n==== test.sh: done ====\n'
  echo "total: $passed passed, $failed failed"
  [ "$failed" -eq 0 ]
  exit
}

# run_stage NAME COMMAND...: runs it with its output also in $LOGS/NAME.log;
# a ctest summary line in the output counts its tests, otherwise the stage
# counts as one test.
run_stage() {
  local name=$1
  shift
  header "$name"
  local t0=$SECONDS
  mkdir -p "$LOGS"
  local log="$LOGS/$name.log"
  "$@" 2>&1 | tee "$log"
  local rc=${PIPESTATUS[0]}
  local line
  line=$(grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -1)
  if [ -n "$line" ]; then
    local bad total
    bad=$(echo "$line" | sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1/')
    total=$(echo "$line" | sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\2/')
    passed=$((passed + total - bad))
    failed=$((failed + bad))
    # A stage that failed after its tests passed (e.g. a sanitizer report at exit).
    if [ "$rc" -ne 0 ] && [ "$bad" -eq 0 ]; then failed=$((failed + 1)); fi
  elif [ "$rc" -eq 0 ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
  fi
  echo "test.sh: stage $name: exit $rc ($((SECONDS - t0)) s)"
  return 0
}

header "setup: packages and build"
if ! scripts/install-deps.sh || ! scripts/build.sh -DPLTRACK_WERROR=ON; then
  failed=$((failed + 1))
  finish
fi

run_stage ctest bash -c 'cd build && ctest --output-on-failure -j "$(nproc)"'

if [ "${PLTRACK_QUICK:-0}" = 1 ]; then
  header "PLTRACK_QUICK=1: aarch64 stage, sanitizer suites and fuzzing skipped"
else
  if [ "${PLTRACK_AARCH64:-1}" = 0 ]; then
    header "PLTRACK_AARCH64=0: aarch64 stage skipped"
  elif [ "$(uname -m)" != x86_64 ]; then
    header "aarch64 stage skipped: it cross-builds from an x86-64 host"
  else
    run_stage aarch64 scripts/test-aarch64.sh
  fi
  run_stage sanitize scripts/sanitize.sh
  run_stage tsan scripts/tsan.sh
  run_stage fuzz scripts/fuzz.sh "${PLTRACK_FUZZ_SECONDS:-30}"
fi
finish
