// The event messages of ROS (dvs_msgs/EventArray,
// prophesee_event_msgs/EventArray, event_camera_msgs/EventPacket with evt3;
// layouts in io/rosbag_format.hpp) decoded into events: what the bag reader
// does with each message of its topic, for any source of serialized
// messages (a bag's records; the ROS node's subscription, through the
// public API's RosEventDecoder). EventPacket payloads continue one EVT 3.0
// word stream from message to message.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "core/events.hpp"
#include "io/evt3_decoder.hpp"
#include "io/rosbag_records.hpp"
#include "io/validator.hpp"

namespace pltrack::io {

class RosEventMessages {
 public:
  // `where` turns an offset into the messages' buffer (the `buf` of start)
  // into an error position; `sensor`, if set, overrides the messages' size.
  RosEventMessages(EventValidator& validator, std::function<std::string(std::uint64_t)> where,
                   std::optional<SensorSize> sensor)
      : validator_(validator), where_(where), sensor_override_(sensor), evt3_(validator, std::move(where)) {}

  // Parses the head of a message of `kind` (`type` and `topic` name it in
  // errors), bytes [off, off + n) of `buf`, and sets the sensor size from
  // the first message; its events follow through drain().
  void start(rosbag::Kind kind, const std::string& type, const std::string& topic, const std::uint8_t* buf,
             std::size_t off, std::size_t n);
  // Appends up to max_events events of the started message (and of an
  // EVT 3.0 vector word left pending).
  void drain(EventBatch& out, std::size_t max_events);
  // Whether the started message is used up (nothing pending either).
  bool done() const { return pos_ == end_ && !evt3_.pending(); }
  // Whether a pending vector word holds events (drain() hands them out first).
  bool pending() const { return evt3_.pending(); }
  bool sensor_known() const { return sensor_known_; }

 private:
  [[noreturn]] void fail_at(std::uint64_t off, const std::string& what) const { validator_.fail(where_(off), what); }
  void set_sensor(std::uint64_t width, std::uint64_t height, std::size_t off, const std::string& topic);
  void emit_array(EventBatch& out, std::size_t max_events);

  EventValidator& validator_;
  std::function<std::string(std::uint64_t)> where_;
  std::optional<SensorSize> sensor_override_;
  bool sensor_known_ = false;
  rosbag::Kind kind_ = rosbag::Kind::None;
  const std::uint8_t* buf_ = nullptr;
  std::size_t pos_ = 0, end_ = 0;
  Evt3Decoder evt3_;
};

}  // namespace pltrack::io
