#!/usr/bin/env bash
# A picture of pltrack_node's markers in rviz (docs/images/rviz.png): a
# simulated power-line flight made into a dvs_msgs bag, played into the node
# at its own pace, rviz on a virtual display (Xvfb, software GL) showing
# ~markers (the lines in their state colours, their IDs beside them), and a
# screenshot AT seconds into the flight.
#   scripts/rviz-picture.sh [OUT.png] [--at S]
# Needs the catkin workspace scripts/ros-check.sh builds (build/ros-ws) and
# apt-get install rviz xvfb x11-apps imagemagick libgl1-mesa-dri.
# rviz shows ROS axes: the view looks from behind the image plane, so that
# x is right and y down as in the image.
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/images/rviz.png at=4
while [ $# -gt 0 ]; do
  case "$1" in
    --at) at="$2"; shift 2 ;;
    *) out="$1"; shift ;;
  esac
done
out=$(realpath -m "$out")
export PATH=/usr/bin:$PATH
for tool in rviz Xvfb xwd convert; do
  command -v "$tool" >/dev/null || { echo "rviz-picture: $tool not found (apt-get install rviz xvfb x11-apps imagemagick)" >&2; exit 1; }
done
ws=build/ros-ws
[ -f "$ws/devel/setup.bash" ] || { echo "rviz-picture: no $ws: run scripts/ros-check.sh once (it builds the workspace)" >&2; exit 1; }
# shellcheck disable=SC1091
set +u; source "$ws/devel/setup.bash"; set -u
bin=$ws/devel/lib/pltrack_ros

tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  sleep 0.5
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap "cleanup 2>/dev/null" EXIT

build/pltrack simulate powerline-flight --seed 1 --duration $((at + 2)) --out "$tmp/flight.bin" --quiet
"$bin/pltrack_make_bag" "$tmp/flight.bin" "$tmp/flight.bag" dvs_msgs/EventArray /dvs/events >/dev/null

# 346 x 260 px at the node's 0.01 m per px: the image spans 3.46 x 2.6 m.
cat >"$tmp/view.rviz" <<'EOF'
Panels: []
Visualization Manager:
  Class: ""
  Displays:
    - Class: rviz/MarkerArray
      Enabled: true
      Marker Topic: /pltrack_node/markers
      Name: pltrack lines
      Namespaces: {}
      Queue Size: 100
      Value: true
  Enabled: true
  Global Options:
    Background Color: 20; 24; 32
    Fixed Frame: camera
    Frame Rate: 30
  Name: root
  Tools: []
  Value: true
  Views:
    Current:
      Class: rviz/Orbit
      Distance: 4.2
      Focal Point:
        X: 1.73
        Y: 1.3
        Z: 0
      Name: Current View
      Near Clip Distance: 0.01
      Pitch: -1.5697963
      Target Frame: <Fixed Frame>
      Value: Orbit (rviz)
      Yaw: 1.5707963
    Saved: ~
Window Geometry:
  Height: 700
  Hide Left Dock: true
  Hide Right Dock: true
  Width: 900
  X: 0
  Y: 0
EOF

display=:$(( 90 + RANDOM % 100 ))
Xvfb "$display" -screen 0 900x700x24 -nolisten tcp >"$tmp/xvfb.log" 2>&1 &
pids+=($!)
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1 ROS_HOME=$tmp/ros ROS_LOG_DIR=$tmp/log
roscore -p "$port" >"$tmp/roscore.log" 2>&1 &
pids+=($!)
wait_for() {  # wait_for SECONDS WHAT COMMAND...
  local until=$(( $(date +%s) + $1 )) what=$2
  shift 2
  until "$@" >/dev/null 2>&1; do
    if [ "$(date +%s)" -ge "$until" ]; then echo "rviz-picture: timed out waiting for $what" >&2; return 1; fi
    sleep 0.2
  done
}
wait_for 60 roscore rosparam get /rosdistro
"$bin/pltrack_node" _topic:=/dvs/events >"$tmp/node.log" 2>&1 &
pids+=($!)
DISPLAY=$display LIBGL_ALWAYS_SOFTWARE=1 rviz -d "$tmp/view.rviz" >"$tmp/rviz.log" 2>&1 &
pids+=($!)
listening() { rostopic info /pltrack_node/markers 2>/dev/null | grep -q rviz && rostopic info /dvs/events 2>/dev/null | grep -q pltrack_node; }
wait_for 120 "rviz and the node" listening || { tail -20 "$tmp/rviz.log" "$tmp/node.log" >&2; exit 1; }
sleep 2  # rviz's first frames
rosbag play --quiet --duration="$at" "$tmp/flight.bag" >"$tmp/play.log" 2>&1
sleep 2  # the last tick's markers drawn
mkdir -p "$(dirname "$out")"
xwd -root -silent -display "$display" | convert xwd:- -trim +repage "$out"
echo "rviz-picture: wrote $out (the flight at $at s)"
