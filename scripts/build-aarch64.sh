#!/usr/bin/env bash
# Cross-builds everything (CLI, tests, benchmarks) for aarch64 into
# build-aarch64/ (Release) with Debian's g++-aarch64-linux-gnu and the arm64
# packages of the dependencies, through cmake/aarch64-linux-gnu.cmake.
# Installs what is missing first (scripts/install-deps-aarch64.sh).
# Extra arguments go to cmake. OpenCL is off by default here (the package
# then needs no OpenCL loader); pass -DPLTRACK_OPENCL=ON to cross-compile the
# OpenCL backend as well (scripts/test-aarch64.sh does, and tests it on an
# arm64 PoCL under qemu: docs/tx2.md). The Python
# module is left out (it would be built for the host's x86-64 interpreter).
# PLTRACK_AARCH64_BUILD_DIR overrides the build folder.
set -euo pipefail
cd "$(dirname "$0")/.."
[ "${PLTRACK_SKIP_DEPS:-0}" = 1 ] || scripts/install-deps-aarch64.sh
dir="${PLTRACK_AARCH64_BUILD_DIR:-build-aarch64}"
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE="$PWD/cmake/aarch64-linux-gnu.cmake" \
  -DPLTRACK_OPENCL=OFF -DPLTRACK_PYTHON=OFF "$@"
cmake --build "$dir" -j "$(nproc)"
