#!/usr/bin/env bash
# The aarch64 build and the cross-architecture identity test (docs/tx2.md):
#   1. cross-builds everything into build-aarch64/ (scripts/build-aarch64.sh);
#   2. checks that the aarch64 pltrack holds no fused multiply-add instruction
#      (FMA rounds differently from the x86-64 multiply-then-add);
#   3. runs the aarch64 test suite under qemu-aarch64-static, the OpenCL
#      backend on an arm64 PoCL (scripts/pocl-arm64.sh) included; its
#      test_regression must produce the very digests pinned from the x86-64
#      build (tests/regression/digests.txt) with every backend (reference,
#      tbb, opencl): every shared recording and the simulated streams,
#      tracks, labels and summary;
#   4. compares byte for byte what the x86-64 build/pltrack and the aarch64
#      pltrack write for every simulator scenario (another seed than the
#      digests): events, ground truth and simulation summary; then tracks,
#      labels and evaluation of the same x86-simulated events.
# PLTRACK_AARCH64_TESTS: a ctest -R regex for step 3 (default: every test);
# PLTRACK_AARCH64_EXCLUDE: a ctest -E regex for step 3 (default: the OpenCL
#   identity sweeps over every recording, scenario, path and compute-unit
#   count, 10-20 minutes under qemu; the digests run the opencl backend on
#   the same recordings and scenarios, and the kernel, start-up and CLI tests
#   of test_opencl run; and the PresetQuality tests, 13 minutes under qemu:
#   they judge the tracker's behaviour, not the architecture, and the digests
#   of both presets on every scenario and step 4 show that aarch64 gives the
#   same bytes);
# PLTRACK_AARCH64_COMPARE_S: simulated seconds per scenario in step 4 (default 2).
# Needs build/pltrack (x86-64; scripts/build.sh builds it if missing).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)

scripts/build-aarch64.sh -DPLTRACK_WERROR=ON -DPLTRACK_OPENCL=ON
[ -x build/pltrack ] || scripts/build.sh
a64=build-aarch64

echo "test-aarch64: fused multiply-add instructions in $a64/pltrack"
fused=$(aarch64-linux-gnu-objdump -d "$a64/pltrack" | grep -cE $'\t(fmadd|fmsub|fnmadd|fnmsub|fmla|fmls)\t' || true)
if [ "$fused" != 0 ]; then
  echo "test-aarch64: FAIL: $fused fused multiply-add instructions in the aarch64 pltrack:" >&2
  aarch64-linux-gnu-objdump -dC "$a64/pltrack" | grep -E $'^[0-9a-f]+ <|\t(fmadd|fmsub|fnmadd|fnmsub|fmla|fmls)\t' |
    grep -B1 -E $'\t(fm|fnm)' | head -20 >&2
  exit 1
fi
echo "test-aarch64: none ($(( $(date +%s) - start )) s so far)"

echo "test-aarch64: the aarch64 test suite under qemu (OpenCL on an arm64 PoCL)"
# The guest environment only (qemu's QEMU_SET_ENV): host processes keep theirs.
export "$(scripts/pocl-arm64.sh "$a64/pocl-arm64" --env)"
exclude="${PLTRACK_AARCH64_EXCLUDE-OpenClIdentity\.(EverySharedRecording|SimulatedScenarios|EveryPath|EveryComputeUnit|AprilTagNeedsFew)|PresetQuality\.}"
ctest_args=(--output-on-failure -j "$(nproc)")
[ -z "${PLTRACK_AARCH64_TESTS:-}" ] || ctest_args+=(-R "$PLTRACK_AARCH64_TESTS")
[ -z "$exclude" ] || ctest_args+=(-E "$exclude")
(cd "$a64" && ctest "${ctest_args[@]}")
echo "test-aarch64: suite passed ($(( $(date +%s) - start )) s so far)"

echo "test-aarch64: x86-64 and aarch64 outputs, byte for byte"
secs="${PLTRACK_AARCH64_COMPARE_S:-2}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
x86() { "$root/build/pltrack" "$@"; }
arm() { "$root/scripts/run-aarch64.sh" "$@"; }
root=$PWD
scenarios=$(build/pltrack simulate --list | sed -n 's/^\([a-z0-9-]*\): .*/\1/p')
[ -n "$scenarios" ] || { echo "test-aarch64: FAIL: no scenarios listed" >&2; exit 1; }
quiet() {  # quiet LOG COMMAND...: the command's output goes to LOG, shown when it fails
  local log=$1
  shift
  "$@" >>"$log" 2>&1 || { cat "$log" >&2; echo "test-aarch64: FAIL: $*" >&2; exit 1; }
}
failed=0
same() {  # same WHAT FILE_X86 FILE_ARM
  if cmp -s "$2" "$3"; then
    echo "  same   $1 ($(wc -c <"$2") bytes)"
  else
    echo "  DIFFER $1: $(cmp "$2" "$3" 2>&1 | head -1)"
    failed=1
  fi
}
for s in $scenarios; do
  echo " $s, seed 7, $secs s:"
  for arch in x86 arm; do
    d="$tmp/$s-$arch"
    mkdir -p "$d"
    # Relative names: the summary records them.
    (cd "$d" && quiet "$d/log" $arch simulate "$s" --seed 7 --duration "$secs" --out events.bin --truth truth.csv --summary sim.json)
  done
  for f in events.bin truth.csv sim.json; do same "$f" "$tmp/$s-x86/$f" "$tmp/$s-arm/$f"; done
  ev="$tmp/$s-x86/events.bin"
  for arch in x86 arm; do
    d="$tmp/$s-$arch"
    quiet "$d/log" $arch track "$ev" --backend reference --tracks "$d/tracks.csv" --labels "$d/labels.csv"
    quiet "$d/log" $arch evaluate --tracks "$d/tracks.csv" --truth "$tmp/$s-x86/truth.csv" --summary "$d/eval.json"
  done
  for f in tracks.csv labels.csv eval.json; do same "$f" "$tmp/$s-x86/$f" "$tmp/$s-arm/$f"; done
done
if [ "$failed" != 0 ]; then
  echo "test-aarch64: FAIL: the x86-64 and aarch64 builds wrote different bytes" >&2
  exit 1
fi

echo "test-aarch64: the arm64 Debian package (for Jetson boards on Ubuntu)"
(cd "$a64" && quiet "$tmp/cpack.log" cpack -B "$tmp/pkg")
deb=$(ls "$tmp"/pkg/pltrack_*_arm64.deb 2>/dev/null | head -1)
[ -n "$deb" ] || { echo "test-aarch64: FAIL: no pltrack_<version>_arm64.deb" >&2; exit 1; }
[ "$(dpkg-deb -f "$deb" Architecture)" = arm64 ] || { echo "test-aarch64: FAIL: $deb is not arm64" >&2; exit 1; }
echo "  $(basename "$deb"): Depends: $(dpkg-deb -f "$deb" Depends)"
dpkg-deb -x "$deb" "$tmp/root"
first=$(echo "$scenarios" | head -1)
PLTRACK_AARCH64_BIN="$tmp/root/usr/bin/pltrack" \
  quiet "$tmp/deb-run.log" arm track "$tmp/$first-x86/events.bin" --backend reference --tracks "$tmp/deb.csv"
same "tracks of the packaged arm64 pltrack" "$tmp/$first-x86/tracks.csv" "$tmp/deb.csv"
if [ "$failed" != 0 ]; then
  echo "test-aarch64: FAIL: the packaged arm64 pltrack tracks differently" >&2
  exit 1
fi
echo "test-aarch64: passed in $(( $(date +%s) - start )) s"
