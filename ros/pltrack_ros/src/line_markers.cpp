#include "line_markers.hpp"

#include <cmath>

namespace pltrack_ros {

visualization_msgs::MarkerArray line_markers(const std::vector<pltrack::api::TrackRow>& rows, const ros::Time& stamp,
                                             const std::string& frame, double scale) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;  // the lines of the previous tick go
  clear.header.frame_id = frame;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);
  for (const pltrack::api::TrackRow& r : rows) {
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.header.stamp = stamp;
    m.ns = "pltrack";
    m.id = static_cast<int>(r.id);
    m.type = visualization_msgs::Marker::LINE_LIST;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1;
    m.scale.x = 2 * scale;  // 2 px wide
    switch (r.state) {
      case pltrack::api::LineState::Active: m.color.r = 1; break;
      case pltrack::api::LineState::Hibernated: m.color.r = 1; m.color.g = 1; break;
      case pltrack::api::LineState::Initializing: m.color.r = m.color.g = m.color.b = 0.6f; break;
    }
    m.color.a = 1;
    const double dx = std::cos(r.theta_rad) * r.length_px / 2, dy = std::sin(r.theta_rad) * r.length_px / 2;
    geometry_msgs::Point a, b;
    a.x = (r.x - dx) * scale;
    a.y = (r.y - dy) * scale;
    b.x = (r.x + dx) * scale;
    b.y = (r.y + dy) * scale;
    m.points = {a, b};
    out.markers.push_back(m);
    visualization_msgs::Marker label = m;
    label.id = static_cast<int>(r.id) + 1000000;
    label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    label.points.clear();
    label.pose.position.x = r.x * scale;
    label.pose.position.y = r.y * scale;
    label.scale.z = 10 * scale;
    label.text = std::to_string(r.id);
    out.markers.push_back(label);
  }
  return out;
}

}  // namespace pltrack_ros
