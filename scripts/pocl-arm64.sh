#!/usr/bin/env bash
# An arm64 PoCL that runs under qemu-user, for the OpenCL tests of the
# aarch64 build (scripts/test-aarch64.sh). Debian's pocl-opencl-icd:arm64
# cannot be installed beside the cross compiler (scripts/install-deps-aarch64.sh
# says why), so its arm64 packages are downloaded (`apt-get download`, no
# root) and unpacked into DIR, never installed. The arm64 ICD loader
# (ocl-icd-libopencl1:arm64, installed) is pointed at DIR's libpocl by an ICD
# file of its own, and libpocl finds its kernel library and headers relative
# to where it was loaded from, so nothing outside DIR is touched.
#
#   scripts/pocl-arm64.sh DIR         unpack (once) into DIR
#   scripts/pocl-arm64.sh DIR --env   also print QEMU_SET_ENV=...: the guest
#                                     environment that makes qemu-aarch64 runs
#                                     find it (OCL_ICD_VENDORS, LD_LIBRARY_PATH,
#                                     POCL_CACHE_DIR), without changing the
#                                     environment of host (x86-64) processes
# Needs the arm64 architecture in dpkg and its package lists
# (scripts/install-deps-aarch64.sh adds them).
set -euo pipefail
dir="${1:?usage: scripts/pocl-arm64.sh DIR [--env]}"
mode="${2:-}"
# pocl-opencl-icd's arm64 dependencies that the multiarch install lacks (the
# rest, libc6 to libhwloc15, is installed for the cross build). Not taken:
# clang-15 and binutils:arm64. PoCL compiles kernels in-process (libclang),
# and the clang driver links them with the cross linker it finds beside the
# cross compiler (/usr/aarch64-linux-gnu/bin/ld, an x86-64 binary that qemu's
# execve runs natively).
PACKAGES=(pocl-opencl-icd:arm64 libpocl2:arm64 libpocl2-common libclang-cpp15:arm64 libllvm15:arm64
  libclang-common-15-dev:arm64 libz3-4:arm64 libxml2:arm64 libicu72:arm64 libedit2:arm64 libffi8:arm64
  libbsd0:arm64 libmd0:arm64 libtinfo6:arm64 liblzma5:arm64)

root="$dir/root"
if [ ! -f "$dir/.unpacked" ]; then
  rm -rf "$dir"
  mkdir -p "$dir/debs" "$root" "$dir/vendors" "$dir/kcache"
  dir="$(cd "$dir" && pwd)"
  root="$dir/root"
  # (apt warns that root downloads unsandboxed: not an error)
  (cd "$dir/debs" && apt-get download "${PACKAGES[@]}" 2>&1 >/dev/null | grep -v 'unsandboxed' >&2 || true)
  ls "$dir"/debs/*.deb >/dev/null 2>&1 || { echo "pocl-arm64: apt-get download got nothing" >&2; exit 1; }
  for deb in "$dir"/debs/*.deb; do dpkg-deb -x "$deb" "$root"; done
  rm -rf "$dir/debs"
  [ -f "$root/usr/lib/aarch64-linux-gnu/libpocl.so.2" ] || { echo "pocl-arm64: no libpocl.so.2 in the packages" >&2; exit 1; }
  echo "$root/usr/lib/aarch64-linux-gnu/libpocl.so.2" >"$dir/vendors/pocl.icd"
  touch "$dir/.unpacked"
  echo "pocl-arm64: unpacked into $dir" >&2
fi
dir="$(cd "$dir" && pwd)"
root="$dir/root"
if [ "$mode" = --env ]; then
  echo "QEMU_SET_ENV=OCL_ICD_VENDORS=$dir/vendors,LD_LIBRARY_PATH=$root/usr/lib/aarch64-linux-gnu:$root/lib/aarch64-linux-gnu,POCL_CACHE_DIR=$dir/kcache"
fi
