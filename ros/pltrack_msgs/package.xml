<?xml version="1.0"?>
<package format="2">
  <name>pltrack_msgs</name>
  <version>0.1.0</version>
  <description>Messages of pltrack: the lines tracked at each check tick.</description>
  <maintainer email="pltrack@example.org">pltrack developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <build_depend>std_msgs</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>std_msgs</exec_depend>
</package>
