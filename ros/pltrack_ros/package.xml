<?xml version="1.0"?>
<package format="2">
  <name>pltrack_ros</name>
  <version>0.1.0</version>
  <description>pltrack_node: events in (dvs_msgs/EventArray, prophesee_event_msgs/EventArray, event_camera_msgs/EventPacket), tracked lines and rviz markers out, a thin adapter over pltrack's C++ API.</description>
  <maintainer email="pltrack@example.org">pltrack developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>topic_tools</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>pltrack_msgs</depend>
  <depend>rosbag</depend>
  <depend>dvs_msgs</depend>
  <depend>prophesee_event_msgs</depend>
  <depend>event_camera_msgs</depend>
</package>
