#!/usr/bin/env bash
# Builds the whole project with AddressSanitizer + UBSan (PLTRACK_SANITIZE=ON)
# into build-asan/ and runs the WHOLE ctest suite under them. Any sanitizer
# report fails the test that triggered it. Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DPLTRACK_SANITIZE=ON -DPLTRACK_BUILD_BENCH=OFF "$@"
cmake --build build-asan -j "$(nproc)"
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:check_initialization_order=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
cd build-asan
ctest --output-on-failure -j "$(nproc)"
