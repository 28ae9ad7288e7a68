#!/usr/bin/env bash
# The GPU check, for a machine with an NVIDIA GPU (its driver supplies the
# OpenCL ICD; the loader and headers come from Debian through
# scripts/install-deps.sh): build, `pltrack devices`, the OpenCL tests and
# the pinned digests on the GPU device, the backend benchmarks. Each step has
# a time limit, all of them together under 8 minutes; a failed step is
# recorded and the next one still runs. Every log and summary.txt go to one
# folder:
#
#   scripts/gpu-check.sh [OUT_DIR]     (default: out/gpu-check-<UTC time>)
set -uo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/gpu-check-$(date -u +%Y%m%dT%H%M%SZ)}"
mkdir -p "$out"
build="${PLTRACK_GPU_BUILD:-build-gpu}"  # an existing build folder may be reused
deadline=$(( $(date +%s) + 470 ))  # 7 min 50 s for everything
summary="$out/summary.txt"
: > "$summary"
status=0

# step NAME LIMIT_S COMMAND...: runs within min(LIMIT_S, time left), logs to OUT/NAME.log.
step() {
  local name="$1" limit="$2"
  shift 2
  local left=$(( deadline - $(date +%s) ))
  [ "$limit" -gt "$left" ] && limit=$left
  if [ "$limit" -le 0 ]; then
    echo "$name: SKIPPED (out of time)" | tee -a "$summary"
    status=1
    return 1
  fi
  local t0=$(date +%s)
  timeout --kill-after=10 "$limit" "$@" > "$out/$name.log" 2>&1
  local rc=$?
  local verdict=ok
  [ $rc -eq 124 ] && verdict="TIMEOUT after ${limit}s"
  [ $rc -ne 0 ] && [ $rc -ne 124 ] && verdict="FAILED (exit $rc)"
  echo "$name: $verdict, $(( $(date +%s) - t0 )) s (log: $name.log)" | tee -a "$summary"
  [ $rc -eq 0 ] || status=1
  return $rc
}

{
  echo "gpu-check $(date -u +%FT%TZ) on $(hostname), commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "cpu: $(nproc) hardware threads, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
} | tee -a "$summary"

step packages 150 scripts/install-deps.sh
step driver 20 bash -c 'nvidia-smi; rc=$?; echo; echo "OpenCL ICDs:"; ls -l /etc/OpenCL/vendors/ && cat /etc/OpenCL/vendors/*.icd; exit $rc'
step build 240 bash -c "cmake -S . -B $build -DCMAKE_BUILD_TYPE=Release -DPLTRACK_WERROR=ON && cmake --build $build -j $(nproc)"
step devices 30 "$build/pltrack" devices

f="$build/dense-64-5s.bin"  # the benchmarks' stream
[ -f "$f" ] || step simulate 60 "$build/pltrack" simulate dense-64 --seed 1 --duration 5 --out "$f"

# The first GPU of the device list; the tests and benchmarks run on it.
gpu=$(awk '/^  device [0-9]+/ { d = $2; sub(":", "", d) } /type GPU/ && d != "" { print d; exit }' "$out/devices.log" 2>/dev/null)
if [ -z "$gpu" ]; then
  echo "gpu: no OpenCL GPU device in the list (is the NVIDIA driver's ICD installed?)" | tee -a "$summary"
  status=1
else
  echo "gpu: OpenCL device $gpu: $(grep -m1 "^  device $gpu[ :]" "$out/devices.log" | sed 's/^ *//')" | tee -a "$summary"
  export PLTRACK_OPENCL_DEVICE="$gpu"
  step opencl-tests 180 "$build/tests/opencl/test_opencl"
  step digests 120 "$build/tests/regression/test_regression"
  step bench-backends 120 "$build/bench/bench_backends" --long "$f" --benchmark_filter='batch:(65536|1000000)' \
    --benchmark_color=false --benchmark_out="$out/bench_backends.json" --benchmark_out_format=json
  step track-gpu 30 "$build/pltrack" track "$f" --backend opencl --summary "$out/track-opencl-summary.json"
fi
if [ -x "$build/bench/bench_tbb" ] && [ -f "$f" ]; then
  step bench-tbb 90 "$build/bench/bench_tbb" --input "$f" --benchmark_color=false
fi
# The tables of the benchmark logs, for a quick read.
for b in bench-backends bench-tbb; do
  [ -f "$out/$b.log" ] && { echo; echo "$b:"; grep '^|' "$out/$b.log"; } >> "$summary"
done
echo "gpu-check: $( [ $status -eq 0 ] && echo PASSED || echo 'FAILED (see above)' ); results in $out" | tee -a "$summary"
exit $status
