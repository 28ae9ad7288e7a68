#!/usr/bin/env bash
# Builds the tbb backend's tests with ThreadSanitizer (PLTRACK_TSAN=ON) into
# build-tsan/ and runs the ones that exercise its threads, and the decoding
# ahead of tracker/read_ahead.hpp (the OpenCL backend's feed): the tiled filter,
# the match grid, whole-stream identity on synthetic streams (Tracker::push)
# and on short files through the pipeline (run_track), with 1, 2, 3 and 8
# threads. Any race report fails the run. The long sweeps (shared
# recordings, simulated scenarios) are left out: they add no kind of
# hand-over the short ones lack and would take many minutes under TSan.
# Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Release -DPLTRACK_TSAN=ON -DPLTRACK_BUILD_BENCH=OFF -DPLTRACK_OPENCL=OFF "$@"
cmake --build build-tsan -j "$(nproc)" --target test_tbb test_read_ahead
if [ ! -x build-tsan/tests/tbb/test_tbb ]; then
  echo "tsan.sh: no tbb backend in this build (oneTBB not found)" >&2
  exit 1
fi
# libtbb itself is not instrumented: tbb/handoff.hpp states its hand-overs
# to TSan, and the suppressions name only oneTBB's own internals
# (scripts/tsan.supp says why each is there).
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/scripts/tsan.supp}"
build-tsan/tests/tbb/test_tbb --gtest_filter='TileFilter.*:MatchGrid.*:TbbIdentity.Synthetic*:TbbIdentity.NewObjects*:TbbIdentity.Pipelined*:TbbIdentity.ATrickle*:TbbIdentity.SoloStretches*:ContentionGuard.*:SchedstatSource.*:TbbIdentity.ParallelChecks*:TbbCrossing.*:TbbLoop.*'
build-tsan/tests/tracker/test_read_ahead
