#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine and runs the whole test suite,
# then the aarch64 cross build with its suite under qemu and the
# cross-architecture identity test (scripts/test-aarch64.sh, x86-64 hosts;
# PLTRACK_AARCH64=0 skips it), the same suite under ASan + UBSan and a short
# fuzzing run of every event reader (PLTRACK_QUICK=1 skips these three;
# PLTRACK_FUZZ_SECONDS sets the fuzzing time per target, default 30).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DPLTRACK_WERROR=ON
(cd build && ctest --output-on-failure -j "$(nproc)")
if [ "${PLTRACK_QUICK:-0}" = 1 ]; then
  echo "test.sh: PLTRACK_QUICK=1: aarch64 stage, sanitizer suite and fuzzing skipped"
  exit 0
fi
if [ "${PLTRACK_AARCH64:-1}" = 0 ]; then
  echo "test.sh: PLTRACK_AARCH64=0: aarch64 stage skipped"
elif [ "$(uname -m)" != x86_64 ]; then
  echo "test.sh: aarch64 stage skipped: it cross-builds from an x86-64 host"
else
  scripts/test-aarch64.sh
fi
scripts/sanitize.sh
scripts/fuzz.sh "${PLTRACK_FUZZ_SECONDS:-30}"
