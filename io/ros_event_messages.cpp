#include "io/ros_event_messages.hpp"

#include <string_view>

namespace pltrack::io {

using namespace rosbag;

void RosEventMessages::start(Kind kind, const std::string& type, const std::string& topic, const std::uint8_t* buf,
                             std::size_t off, std::size_t n) {
  std::size_t pos = off;
  const std::size_t end = off + n;
  auto need = [&](std::uint64_t bytes, const char* what) {
    if (bytes > end - pos) fail_at(pos, type + " message cut off in its " + what);
  };
  auto u = [&](int bytes, const char* what) {
    need(static_cast<std::uint64_t>(bytes), what);
    const std::uint64_t v = le(buf + pos, bytes);
    pos += static_cast<std::size_t>(bytes);
    return v;
  };
  u(4, "header");  // seq
  u(8, "header");  // stamp
  const std::uint64_t frame_id = u(4, "header");
  need(frame_id, "header frame_id");
  pos += static_cast<std::size_t>(frame_id);
  const std::uint64_t height = u(4, "height");
  const std::uint64_t width = u(4, "width");
  if (!sensor_known_) set_sensor(width, height, off, topic);
  if (kind == Kind::EventArray) {
    const std::uint64_t count = u(4, "event count");
    if (count * kEventBytes != end - pos) {
      fail_at(off, "EventArray message of " + std::to_string(n) + " bytes does not hold its " + std::to_string(count) +
                       " events of 13 bytes");
    }
  } else {
    u(8, "seq");
    u(8, "time_base");
    const std::uint64_t enc_len = u(4, "encoding");
    need(enc_len, "encoding");
    const std::string_view encoding(reinterpret_cast<const char*>(buf + pos), static_cast<std::size_t>(enc_len));
    pos += static_cast<std::size_t>(enc_len);
    if (encoding != "evt3") {
      fail_at(off, "EventPacket encoding \"" + std::string(encoding.substr(0, 20)) + "\" (only evt3 is supported)");
    }
    if (u(1, "is_bigendian") != 0) fail_at(off, "big-endian EventPacket (little-endian EVT 3.0 expected)");
    const std::uint64_t len = u(4, "events");
    if (len != end - pos || len % 2 != 0) {
      fail_at(off, "EventPacket events of " + std::to_string(len) + " bytes (" + std::to_string(end - pos) +
                       " left in the message; EVT 3.0 words are 2 bytes)");
    }
  }
  kind_ = kind;
  buf_ = buf;
  pos_ = pos;
  end_ = end;
}

void RosEventMessages::set_sensor(std::uint64_t width, std::uint64_t height, std::size_t off, const std::string& topic) {
  sensor_known_ = true;
  if (sensor_override_) {
    validator_.set_sensor(*sensor_override_);
  } else if (width >= 1 && height >= 1 && width <= 32767 && height <= 32767) {
    validator_.set_sensor(SensorSize{static_cast<int>(width), static_cast<int>(height)});
  } else {
    fail_at(off, "first message of " + topic + " gives sensor size " + std::to_string(width) + "x" +
                     std::to_string(height) + ": pass --sensor WxH");
  }
}

void RosEventMessages::drain(EventBatch& out, std::size_t max_events) {
  while (out.size() < max_events) {
    if (evt3_.pending()) {
      evt3_.drain(out, max_events);
      continue;
    }
    if (pos_ == end_) return;
    if (kind_ == Kind::EventArray) {
      emit_array(out, max_events);
    } else {
      while (out.size() < max_events && pos_ < end_ && !evt3_.pending()) {
        evt3_.word(static_cast<std::uint16_t>(le(buf_ + pos_, 2)), pos_, out, max_events);
        pos_ += 2;
      }
    }
  }
}

void RosEventMessages::emit_array(EventBatch& out, std::size_t max_events) {
  while (out.size() < max_events && pos_ < end_) {
    const std::uint8_t* e = buf_ + pos_;
    const std::size_t at = pos_;
    pos_ += kEventBytes;
    const std::int64_t x = static_cast<std::int64_t>(le(e, 2));
    const std::int64_t y = static_cast<std::int64_t>(le(e + 2, 2));
    const std::uint64_t nsecs = le(e + 8, 4);
    const Micros t = static_cast<Micros>(le(e + 4, 4) * 1000000 + (nsecs + 500) / 1000);
    if (e[12] > 1) fail_at(at + 12, "polarity " + std::to_string(e[12]) + " (bool 0 or 1 expected)");
    if (validator_.accept(t, x, y, [&] { return where_(at); })) {
      out.push_back(Event{t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), e[12]});
    }
  }
}

}  // namespace pltrack::io
