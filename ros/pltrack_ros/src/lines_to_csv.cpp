// pltrack_lines_to_csv: pltrack_msgs/LineArray messages (~topic, default
// /pltrack_node/lines) written as the tracks CSV that `pltrack track
// --tracks` writes (~out, a file), one message's rows at a time; also
// publishes ~rows (std_msgs/UInt64, latched), the rows written so far.
// scripts/ros-check.sh compares its output with the CLI's.
#include <ros/ros.h>
#include <std_msgs/UInt64.h>

#include <pltrack_msgs/LineArray.h>

#include <cstdio>
#include <pltrack/pltrack.hpp>
#include <string>

int main(int argc, char** argv) {
  ros::init(argc, argv, "pltrack_lines_to_csv");
  ros::NodeHandle nh, pnh("~");
  std::string topic, out_path;
  pnh.param<std::string>("topic", topic, "/pltrack_node/lines");
  if (!pnh.getParam("out", out_path)) {
    ROS_FATAL("pltrack_lines_to_csv: ~out (the CSV file) is required");
    return 2;
  }
  FILE* out = std::fopen(out_path.c_str(), "w");
  if (!out) {
    ROS_FATAL("pltrack_lines_to_csv: cannot write %s", out_path.c_str());
    return 1;
  }
  std::fputs(pltrack::api::track_csv_header().c_str(), out);
  std::fflush(out);
  ros::Publisher rows_pub = pnh.advertise<std_msgs::UInt64>("rows", 1, true);
  std::uint64_t rows = 0;
  std_msgs::UInt64 none;
  none.data = 0;
  rows_pub.publish(none);  // latched: the count is there before any row
  const auto on_lines = [&](const pltrack_msgs::LineArray::ConstPtr& msg) {
    const std::int64_t t = static_cast<std::int64_t>(msg->header.stamp.sec) * 1000000 + msg->header.stamp.nsec / 1000;
    for (const pltrack_msgs::Line& l : msg->lines) {
      pltrack::api::TrackRow r;
      r.t_us = t;
      r.id = l.id;
      r.state = static_cast<pltrack::api::LineState>(l.state);
      r.x = l.x;
      r.y = l.y;
      r.theta_rad = l.theta;
      r.length_px = l.length;
      r.vx_px_s = l.vx;
      r.vy_px_s = l.vy;
      r.events = l.events;
      std::fputs(pltrack::api::track_csv(r).c_str(), out);
      ++rows;
    }
    std::fflush(out);
    std_msgs::UInt64 n;
    n.data = rows;
    rows_pub.publish(n);
  };
  const boost::function<void(const pltrack_msgs::LineArray::ConstPtr&)> callback = on_lines;
  ros::Subscriber sub = nh.subscribe<pltrack_msgs::LineArray>(topic, 100000, callback, ros::VoidConstPtr(),
                                                              ros::TransportHints().tcpNoDelay());
  ros::spin();
  std::fclose(out);
  return 0;
}
