<?xml version="1.0"?>
<package format="2">
  <name>prophesee_event_msgs</name>
  <version>0.0.0</version>
  <description>The prophesee_event_msgs message types as their public definitions give them, for scripts/ros-check.sh (it writes test bags with them). Not installed.</description>
  <maintainer email="pltrack@example.org">pltrack developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <build_depend>std_msgs</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>std_msgs</exec_depend>
</package>
