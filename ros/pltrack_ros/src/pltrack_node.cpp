// pltrack_node: the line tracker as a ROS 1 node, a thin adapter over
// pltrack's public C++ API (so a ROS 2 node can reuse the same library).
//
// Subscribes to ~topic (default /dvs/events) of type dvs_msgs/EventArray,
// prophesee_event_msgs/EventArray or event_camera_msgs/EventPacket (evt3),
// whichever the publisher has (one generic subscription: the node needs
// none of those packages), the sensor size from the messages. Messages are
// decoded as `pltrack track rec.bag` decodes a bag and tracked strictly in
// order, from a deep queue (~queue_size, default 100000): nothing is lost.
// Publishes, at every check tick (20 ms of event time):
//   ~lines    pltrack_msgs/LineArray, stamped with the tick's time
//   ~markers  visualization_msgs/MarkerArray for rviz (~frame_id, ~marker_scale m per px)
// and per message received:
//   ~delay_ms std_msgs/Float64: receipt to the end of its processing (its rows published)
//   ~events   std_msgs/UInt64 (latched): events processed so far
// Parameters: ~backend (auto), ~threads, ~preset (paper), ~params (a JSON
// file), and every tracker parameter by its name (`pltrack params`).
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <std_msgs/UInt64.h>
#include <topic_tools/shape_shifter.h>
#include <visualization_msgs/MarkerArray.h>

#include <pltrack_msgs/LineArray.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <pltrack/pltrack.hpp>
#include <string>
#include <vector>

#include "line_markers.hpp"

namespace pltrack_ros {
namespace {

// A parameter server value as `--set name=value` takes it.
std::string param_text(const XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return static_cast<bool>(v) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt: return std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(v));
      return buf;
    }
    case XmlRpc::XmlRpcValue::TypeString: return static_cast<std::string>(v);
    default: throw pltrack::api::Error("a parameter that is not a number, a boolean or a string");
  }
}

ros::Time tick_stamp(std::int64_t t_us) {
  return ros::Time(static_cast<std::uint32_t>(t_us / 1000000), static_cast<std::uint32_t>(t_us % 1000000) * 1000);
}

class Node {
 public:
  Node(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    pnh.param<std::string>("topic", topic_, "/dvs/events");
    pnh.param<std::string>("frame_id", frame_, "camera");
    pnh.param("marker_scale", marker_scale_, 0.01);
    pnh.param<std::string>("backend", options_.backend, "auto");
    pnh.param<std::string>("preset", options_.preset, "robust");
    pnh.param<std::string>("params", options_.params_file, "");
    pnh.param("threads", options_.threads, 0);
    for (const std::string& name : pltrack::api::parameter_names()) {
      XmlRpc::XmlRpcValue v;
      if (pnh.getParam(name, v)) options_.params.emplace_back(name, param_text(v));
    }
    int queue = 100000;
    pnh.param("queue_size", queue, queue);
    lines_pub_ = pnh.advertise<pltrack_msgs::LineArray>("lines", 10000);
    markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 100);
    delay_pub_ = pnh.advertise<std_msgs::Float64>("delay_ms", 10000);
    events_pub_ = pnh.advertise<std_msgs::UInt64>("events", 1, true);
    // The options are checked now, before any message: a bad parameter stops the node at once.
    pltrack::api::Tracker check({346, 260}, options_);
    sub_ = nh.subscribe<topic_tools::ShapeShifter>(topic_, static_cast<std::uint32_t>(queue), &Node::on_message, this,
                                                   ros::TransportHints().tcpNoDelay());
    ROS_INFO("pltrack_node: %s on %s (backend %s, preset %s)", pltrack::api::version().c_str(), topic_.c_str(),
             options_.backend.c_str(), options_.preset.c_str());
  }

  ~Node() {
    if (!tracker_) return;
    try {
      const pltrack::api::Summary s = tracker_->finish();
      ROS_INFO("pltrack_node: %llu events, %llu lines with an ID (%s backend)", static_cast<unsigned long long>(s.events),
               static_cast<unsigned long long>(s.lines_with_id), s.backend.c_str());
    } catch (const pltrack::api::Error& e) {
      ROS_ERROR("pltrack_node: %s", e.what());
    }
  }

  bool failed() const { return failed_; }

 private:
  void on_message(const topic_tools::ShapeShifter::ConstPtr& msg) {
    if (failed_) return;
    const auto received = std::chrono::steady_clock::now();
    try {
      if (!decoder_) {
        if (!pltrack::api::RosEventDecoder::supports(msg->getDataType())) {
          throw pltrack::api::Error(topic_ + ": message type " + msg->getDataType() + " holds no events pltrack reads");
        }
        decoder_.emplace(msg->getDataType(), topic_);
      }
      bytes_.resize(msg->size());
      ros::serialization::OStream out(bytes_.data(), static_cast<std::uint32_t>(bytes_.size()));
      msg->write(out);
      events_.clear();
      decoder_->decode(bytes_.data(), bytes_.size(), events_);
      if (!tracker_) start(decoder_->sensor());
      tracker_->push(events_);
      processed_ += events_.size();
    } catch (const pltrack::api::Error& e) {
      ROS_FATAL("pltrack_node: %s", e.what());
      failed_ = true;
      ros::shutdown();
      return;
    }
    std_msgs::Float64 delay;
    delay.data = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - received).count();
    delay_pub_.publish(delay);
    std_msgs::UInt64 count;
    count.data = processed_;
    events_pub_.publish(count);
  }

  void start(pltrack::api::Sensor sensor) {
    tracker_.emplace(sensor, options_);
    tracker_->on_track([this](const pltrack::api::TrackRow& r) { rows_.push_back(r); });
    tracker_->on_tick([this](std::int64_t t) { publish(t); });
  }

  void publish(std::int64_t t_us) {
    pltrack_msgs::LineArray msg;
    msg.header.stamp = tick_stamp(t_us);
    msg.header.frame_id = frame_;
    for (const pltrack::api::TrackRow& r : rows_) {
      pltrack_msgs::Line l;
      l.id = r.id;
      l.state = static_cast<std::uint8_t>(r.state);
      l.x = r.x;
      l.y = r.y;
      l.theta = r.theta_rad;
      l.length = r.length_px;
      l.vx = r.vx_px_s;
      l.vy = r.vy_px_s;
      l.events = r.events;
      msg.lines.push_back(l);
    }
    lines_pub_.publish(msg);
    if (markers_pub_.getNumSubscribers() > 0) markers_pub_.publish(line_markers(rows_, msg.header.stamp, frame_, marker_scale_));
    rows_.clear();
  }

  std::string topic_, frame_;
  double marker_scale_ = 0.01;
  pltrack::api::Options options_;
  ros::Subscriber sub_;
  ros::Publisher lines_pub_, markers_pub_, delay_pub_, events_pub_;
  std::optional<pltrack::api::RosEventDecoder> decoder_;
  std::optional<pltrack::api::Tracker> tracker_;
  std::vector<std::uint8_t> bytes_;
  std::vector<pltrack::api::Event> events_;
  std::vector<pltrack::api::TrackRow> rows_;  // of the tick being decided
  std::uint64_t processed_ = 0;
  bool failed_ = false;
};

}  // namespace
}  // namespace pltrack_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "pltrack_node");
  ros::NodeHandle nh, pnh("~");
  try {
    pltrack_ros::Node node(nh, pnh);
    ros::spin();  // one thread: messages strictly in order
    return node.failed() ? 1 : 0;
  } catch (const pltrack::api::Error& e) {
    ROS_FATAL("pltrack_node: %s", e.what());
    return 1;
  }
}
