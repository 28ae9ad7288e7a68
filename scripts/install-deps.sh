#!/usr/bin/env bash
# Installs every package pltrack needs to build, test and benchmark, from
# Debian 12. Safe to run again. Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libtbb-dev libgtest-dev libgmock-dev libbenchmark-dev
  ocl-icd-opencl-dev opencl-headers opencl-clhpp-headers pocl-opencl-icd clinfo
  liblz4-dev libzstd-dev libbz2-dev nlohmann-json3-dev  # libbz2-dev: bz2 chunks of ROS bags
  time  # /usr/bin/time: peak RSS in scripts/bench.sh
  libhdf5-dev                           # HDF5 (DSEC layout) reader and writer
  python3-dev python3-numpy pybind11-dev python3-h5py   # the Python module and its tests
  clang-14 libclang-rt-14-dev
  libpng-dev libgif-dev ffmpeg          # pltrack render: PNG, GIF, mp4
  python3-matplotlib                    # tools/plot.py (for /usr/bin/python3)
  python3-pip python3-venv python3-setuptools  # pip install . of the Python module
  python3-distributed python3-dask      # pltrack.dask (python/pltrack/dask.py) and its tests
  dpkg-dev                              # cpack's Debian packages (dpkg-shlibdeps)
  # ROS 1 (ros/, scripts/ros-check.sh): roscpp, catkin, message generation,
  # rosbag, roscore, rostopic, the message packages the node uses
  ros-core-dev ros-message-generation libtopic-tools-dev libvisualization-msgs-dev librosbag-dev
  python3-rosbag python3-rostopic python3-roslaunch
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
