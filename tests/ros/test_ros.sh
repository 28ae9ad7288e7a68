#!/usr/bin/env bash
# Bags of every event message type, made from the shared recordings and a
# simulated flight, tracked by pltrack_node through a real roscore and
# rosbag play (scripts/ros-check.sh): the node's rows equal
# `pltrack track BAG --tracks -` byte for byte.
#   test_ros.sh SOURCE_DIR PLTRACK
set -euo pipefail
src=$1 cli=$2
data=${PLTRACK_DATA_DIR:-$src/../shared/data}
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
"$cli" simulate powerline-flight --duration 3 --quiet --out "$t/flight.bin"
cases=("$t/flight.bin|dvs_msgs/EventArray|/dvs/events"
       "$t/flight.bin|event_camera_msgs/EventPacket|/event_camera/events"
       "$t/flight.bin|prophesee_event_msgs/EventArray|/prophesee/camera/cd_events_buffer")
if [ -f "$data/vga_evt2.raw" ]; then
  cases+=("$data/vga_evt2.raw|prophesee_event_msgs/EventArray|/prophesee/camera/cd_events_buffer")
  cases+=("$data/ecd/slider_depth.txt|dvs_msgs/EventArray|/dvs/events")
else
  echo "shared recordings not found ($data): the simulated flight only"
fi
rows=0
for c in "${cases[@]}"; do
  IFS='|' read -r in type topic <<<"$c"
  bag="$t/$(basename "$in").$(echo "$type" | tr / _).bag"
  PLTRACK_ROS_MAKE_BAG="$in,$type,$topic" "$src/scripts/ros-check.sh" "$bag" "$t/ros.csv"
  "$cli" track "$bag" --tracks - --quiet > "$t/cli.csv"
  if ! cmp "$t/ros.csv" "$t/cli.csv"; then
    echo "FAIL: $type from $(basename "$in"): the node's rows differ from pltrack track's" >&2
    diff "$t/ros.csv" "$t/cli.csv" | head -5 >&2
    exit 1
  fi
  n=$(( $(wc -l < "$t/cli.csv") - 1 ))
  echo "ok: $type from $(basename "$in"): $n rows, the same bytes"
  rows=$((rows + n))
done
[ "$rows" -gt 500 ] || { echo "FAIL: only $rows rows to compare" >&2; exit 1; }
