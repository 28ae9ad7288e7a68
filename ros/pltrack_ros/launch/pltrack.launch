<!-- pltrack_node on an event topic: roslaunch pltrack_ros pltrack.launch topic:=/dvs/events
     Any tracker parameter by its name: <param name="line_reach_px" value="8"/> inside the node. -->
<launch>
  <arg name="topic" default="/dvs/events"/>
  <arg name="backend" default="auto"/>
  <arg name="preset" default="robust"/>
  <arg name="params" default=""/>
  <node pkg="pltrack_ros" type="pltrack_node" name="pltrack_node" output="screen" required="true">
    <param name="topic" value="$(arg topic)"/>
    <param name="backend" value="$(arg backend)"/>
    <param name="preset" value="$(arg preset)"/>
    <param name="params" value="$(arg params)"/>
  </node>
</launch>
