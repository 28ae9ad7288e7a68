// rviz markers of the tracked lines: a segment per line (its midpoint,
// direction and length, in pixels times `scale` metres), coloured by state
// as `pltrack render` draws them (ACTIVE red, HIBERNATED yellow,
// INITIALIZING grey), with its ID as text.
#pragma once

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <pltrack/pltrack.hpp>
#include <string>
#include <vector>

namespace pltrack_ros {

visualization_msgs::MarkerArray line_markers(const std::vector<pltrack::api::TrackRow>& rows, const ros::Time& stamp,
                                             const std::string& frame, double scale);

}  // namespace pltrack_ros
