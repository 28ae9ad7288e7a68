#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine and runs the whole test suite,
# then the same suite under ASan + UBSan, the tbb backend's threaded tests
# under ThreadSanitizer and a short fuzzing run of every event reader
# (PLTRACK_QUICK=1 skips those three; PLTRACK_FUZZ_SECONDS sets the fuzzing
# time per target, default 30).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DPLTRACK_WERROR=ON
(cd build && ctest --output-on-failure -j "$(nproc)")
if [ "${PLTRACK_QUICK:-0}" = 1 ]; then
  echo "test.sh: PLTRACK_QUICK=1: sanitizer suites and fuzzing skipped"
  exit 0
fi
scripts/sanitize.sh
scripts/tsan.sh
scripts/fuzz.sh "${PLTRACK_FUZZ_SECONDS:-30}"
