#!/usr/bin/env bash
# Installs what the aarch64 cross build (scripts/build-aarch64.sh) and its
# qemu runs need, from Debian 12: the cross compiler, qemu-user-static, and the
# arm64 packages of the dependencies through multiarch. Safe to run again.
# Needs root (or sudo).
#
# Not installed: pocl-opencl-icd:arm64. Its libpocl2 depends on clang-15:arm64
# -> binutils:arm64 -> binutils-aarch64-linux-gnu:arm64, which cannot be
# installed beside the cross binutils (binutils-aarch64-linux-gnu:amd64) that
# g++-aarch64-linux-gnu needs. The OpenCL headers and the arm64 ICD loader are
# installed, so -DPLTRACK_OPENCL=ON cross-compiles the OpenCL backend; its
# tests run under qemu on an arm64 PoCL unpacked, not installed, by
# scripts/pocl-arm64.sh (docs/tx2.md).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  g++-aarch64-linux-gnu qemu-user-static
  libeigen3-dev nlohmann-json3-dev opencl-headers opencl-clhpp-headers
  libtbb-dev:arm64 libgtest-dev:arm64 libgmock-dev:arm64 libbenchmark-dev:arm64
  ocl-icd-opencl-dev:arm64 liblz4-dev:arm64 libzstd-dev:arm64 libbz2-dev:arm64
  libpng-dev:arm64 libgif-dev:arm64     # pltrack render (PNG, GIF); mp4 through the host ffmpeg
)

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive

if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "install-deps-aarch64: adding the arm64 architecture (multiarch)"
  $SUDO dpkg --add-architecture arm64

fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps-aarch64: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install-deps-aarch64: installing ${missing[*]}"
$SUDO apt-get update
# The arm64 libraries are Multi-Arch: same and must carry the same version as
# their amd64 twins (libc6 among them): apt upgrades the amd64 ones if needed.
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
