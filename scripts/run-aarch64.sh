#!/usr/bin/env bash
# Runs the aarch64 pltrack of scripts/build-aarch64.sh under qemu-user
# (qemu-aarch64-static, Debian's qemu-user-static) with the arm64 multiarch
# libraries: scripts/run-aarch64.sh ARGS... is `pltrack ARGS...` on aarch64.
# Paths in ARGS are as seen from the current folder. qemu timings are not
# speed figures (docs/tx2.md). PLTRACK_AARCH64_BUILD_DIR overrides the build
# folder (default build-aarch64/ of the project).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
dir="${PLTRACK_AARCH64_BUILD_DIR:-$root/build-aarch64}"
bin="${PLTRACK_AARCH64_BIN:-$dir/pltrack}"  # PLTRACK_AARCH64_BIN: another aarch64 pltrack (the packaged one)
if [ ! -x "$bin" ]; then
  echo "run-aarch64: no aarch64 pltrack at $bin; run scripts/build-aarch64.sh first" >&2
  exit 2
fi
qemu="$(command -v qemu-aarch64-static || command -v qemu-aarch64 || true)"
if [ -z "$qemu" ]; then
  echo "run-aarch64: qemu-aarch64-static not found; run scripts/install-deps-aarch64.sh" >&2
  exit 2
fi
exec "$qemu" "$bin" "$@"
