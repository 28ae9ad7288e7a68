#!/usr/bin/env bash
# The ROS node end to end, with a real roscore: tracks BAG through
# pltrack_node and writes the published LineArray rows as a tracks CSV.
#   scripts/ros-check.sh BAG OUT.csv [--topic T]
#   1. builds pltrack (build/, scripts/build.sh), installs it into
#      build/ros-prefix, and the catkin workspace of ros/ against it
#      (build/ros-ws: pltrack_msgs, pltrack_ros, and the three event message
#      packages the test bags are written with);
#   2. starts roscore on a free loopback port, pltrack_node on the bag's
#      event topic (--topic, default: the first event topic, as `pltrack
#      track` picks it) and pltrack_lines_to_csv writing OUT.csv;
#   3. plays BAG with `rosbag play`, waits until the node has processed
#      every event of the topic and the recorder has written what the node
#      published, then stops everything.
# OUT.csv must equal `pltrack track BAG --tracks -` byte for byte
# (tests/ros, CI). PLTRACK_ROS_MAKE_BAG=IN,TYPE,TOPIC instead makes BAG
# from the recording IN first (pltrack_make_bag), for tests.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
[ $# -ge 2 ] || { echo "usage: scripts/ros-check.sh BAG OUT.csv [--topic T]" >&2; exit 2; }
bag=$(realpath -m "$1") out=$(realpath -m "$2") topic=""
shift 2
while [ $# -gt 0 ]; do
  case "$1" in
    --topic) topic="$2"; shift 2 ;;
    *) echo "usage: scripts/ros-check.sh BAG OUT.csv [--topic T]" >&2; exit 2 ;;
  esac
done
# Debian's ROS belongs to /usr/bin/python3 (the python3 first on PATH may be another).
export PATH=/usr/bin:$PATH

[ -x build/pltrack ] || scripts/build.sh >/dev/null
prefix=$root/build/ros-prefix ws=$root/build/ros-ws
cmake --install build --prefix "$prefix" >/dev/null
mkdir -p "$ws/src"
for p in ros/pltrack_msgs ros/pltrack_ros ros/event_msgs/dvs_msgs ros/event_msgs/prophesee_event_msgs ros/event_msgs/event_camera_msgs; do
  ln -sfn "$root/$p" "$ws/src/$(basename "$p")"
done
ln -sfn /usr/share/catkin/cmake/toplevel.cmake "$ws/src/CMakeLists.txt"
# The node builds against the installed library and headers, whose copies
# keep their source times: a new install may not look newer to make. So
# the workspace is rebuilt whenever the install's contents changed.
stamp=$(find "$prefix/lib" "$prefix/include" -type f -exec sha1sum {} + | sort | sha1sum | cut -c1-40)
if [ "$(cat "$ws/.prefix-stamp" 2>/dev/null)" != "$stamp" ]; then
  rm -rf "$ws/build" "$ws/devel"
fi
(cd "$ws" && catkin_make -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" -DPYTHON_EXECUTABLE=/usr/bin/python3 >"$ws/build.log" 2>&1) ||
  { tail -40 "$ws/build.log" >&2; echo "ros-check: the catkin workspace did not build" >&2; exit 1; }
echo "$stamp" >"$ws/.prefix-stamp"
# shellcheck disable=SC1091
set +u; source "$ws/devel/setup.bash"; set -u
bin=$ws/devel/lib/pltrack_ros

if [ -n "${PLTRACK_ROS_MAKE_BAG:-}" ]; then
  IFS=, read -r make_in make_type make_topic <<<"$PLTRACK_ROS_MAKE_BAG"
  "$bin/pltrack_make_bag" "$make_in" "$bag" "$make_type" "$make_topic"
fi

info=$(build/pltrack info "$bag" ${topic:+--topic "$topic"})
[ -n "$topic" ] || topic=$(sed -n 's/.*"topic": "\([^"]*\)", "topics".*/\1/p' <<<"$info")
events=$(sed -E 's/.*"events": ([0-9]+).*/\1/' <<<"$info" | head -1)
[ -n "$topic" ] && [ -n "$events" ] || { echo "ros-check: no event topic in $bag: $info" >&2; exit 1; }

tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1 ROS_HOME=$tmp/ros ROS_LOG_DIR=$tmp/log
roscore -p "$port" >"$tmp/roscore.log" 2>&1 &
pids+=($!)
wait_for() {  # wait_for SECONDS WHAT COMMAND...: until the command succeeds
  local until=$(( $(date +%s) + $1 )) what=$2
  shift 2
  until "$@" >/dev/null 2>&1; do
    if [ "$(date +%s)" -ge "$until" ]; then echo "ros-check: timed out waiting for $what" >&2; return 1; fi
    sleep 0.2
  done
}
wait_for 60 roscore rosparam get /rosdistro || { cat "$tmp/roscore.log" >&2; exit 1; }
"$bin/pltrack_lines_to_csv" _out:="$out" >"$tmp/csv.log" 2>&1 &
pids+=($!)
# Line-buffered, so that node.log has the node's lines when it is stopped.
stdbuf -oL -eL "$bin/pltrack_node" _topic:="$topic" >"$tmp/node.log" 2>&1 &
node=$!
pids+=("$node")
subscribed() { rostopic info "$topic" 2>/dev/null | grep -q pltrack_node && rostopic info /pltrack_node/lines 2>/dev/null | grep -q pltrack_lines_to_csv; }
wait_for 60 "the node and the recorder" subscribed || { cat "$tmp/node.log" >&2; exit 1; }
start=$(date +%s.%N)
# --wait-for-subscribers: rosbag publishes only once the node's connection is
# up (the master listing the node, which subscribed() waits for, comes
# earlier); without it, under load, the first messages went to no one (the
# node's count stopped at 48000 of 50000 once in CI, every thread idle).
rosbag play --quiet --wait-for-subscribers --queue=1000000 --topics "$topic" --bags="$bag" >"$tmp/play.log" 2>&1 ||
  { cat "$tmp/play.log" >&2; echo "ros-check: rosbag play failed" >&2; exit 1; }
# Done when the node's count (latched) reaches the topic's events. A count
# that stops short for 120 s (rosbag play has ended) fails at once, with
# what tells a stuck node from lost messages: its count, its threads'
# states and CPU time, a second apart.
seen=-1 still_since=$(date +%s)
done_events() {
  local n
  n=$(timeout 10 rostopic echo -n 1 /pltrack_node/events 2>/dev/null | sed -n 's/^data: //p' || true)
  [ "$n" = "$events" ] && return 0
  if [ "$n" != "$seen" ]; then seen=$n still_since=$(date +%s); fi
  [ $(( $(date +%s) - still_since )) -lt 120 ] || return 2
  return 1
}
node_state() {
  echo "ros-check: the node's count stopped at ${seen:-none} of $events events; its threads (state, utime+stime ticks, wchan):" >&2
  for _ in 1 2; do
    for task in /proc/"$node"/task/*; do
      echo "  $(basename "$task"): $(awk '{print $3, $14 + $15}' "$task/stat" 2>/dev/null) $(cat "$task/wchan" 2>/dev/null)" >&2
    done
    sleep 1
  done
}
rc=0
until done_events; do
  rc=$?
  if [ "$rc" -eq 2 ] || [ $(( $(date +%s) - ${start%.*} )) -ge 600 ]; then
    node_state
    cat "$tmp/node.log" >&2
    echo "ros-check: timed out waiting for the node to process $events events" >&2
    exit 1
  fi
  sleep 0.2
done
# Every LineArray the node published has reached the recorder once its count
# stops moving (the node publishes them before it counts the events).
last=-1
for _ in $(seq 50); do
  n=$(timeout 10 rostopic echo -n 1 /pltrack_lines_to_csv/rows 2>/dev/null | sed -n 's/^data: //p' || true)
  [ "$n" = "$last" ] && break
  last=$n
  sleep 0.3
done
kill -0 "$node" 2>/dev/null || { cat "$tmp/node.log" >&2; echo "ros-check: pltrack_node died" >&2; exit 1; }
echo "ros-check: $topic of $(basename "$bag"): $events events, $(( $(wc -l <"$out") - 1 )) rows in $(basename "$out")" \
  "($(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN {printf "%.1f", e - s}') s)"
