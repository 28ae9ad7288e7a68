// pltrack_make_bag IN OUT.bag TYPE TOPIC [EVENTS_PER_MESSAGE]: a recording
// as a ROS bag of one of the three event message types, for
// scripts/ros-check.sh (the shared recordings are no bags): the events of
// IN (any format), EVENTS_PER_MESSAGE (default 2000) to a message, each
// stamped at its first event; event_camera_msgs/EventPacket messages hold
// them as EVT 3.0 words (encoding evt3, one word stream across packets).
#include <rosbag/bag.h>

#include <dvs_msgs/EventArray.h>
#include <event_camera_msgs/EventPacket.h>
#include <prophesee_event_msgs/EventArray.h>

#include <cstdio>
#include <cstdlib>
#include <pltrack/pltrack.hpp>
#include <string>
#include <vector>

namespace {

ros::Time stamp(std::int64_t t_us) {
  return ros::Time(static_cast<std::uint32_t>(t_us / 1000000), static_cast<std::uint32_t>(t_us % 1000000) * 1000);
}

template <class Array>
void write_arrays(const std::string& in, rosbag::Bag& bag, const std::string& topic, std::size_t per_message) {
  pltrack::api::Recording rec(in);
  std::vector<pltrack::api::Event> events;
  std::uint32_t seq = 0;
  while (rec.next(events, per_message)) {
    Array msg;
    msg.header.seq = seq++;
    msg.header.stamp = stamp(events.front().t);
    msg.header.frame_id = "camera";
    msg.width = static_cast<std::uint32_t>(rec.sensor().width);
    msg.height = static_cast<std::uint32_t>(rec.sensor().height);
    for (const pltrack::api::Event& e : events) {
      typename decltype(msg.events)::value_type m;
      m.x = e.x;
      m.y = e.y;
      m.ts = stamp(e.t);
      m.polarity = e.p != 0;
      msg.events.push_back(m);
    }
    // Bag times from 1 s on (rosbag refuses time 0); rosbag play paces by them.
    bag.write(topic, stamp(events.front().t + 1000000), msg);
  }
}

// EVT 3.0 words of the events (io/evt3_format.hpp): a time-high word when
// bits 12-23 of the time change (the reader counts the 24-bit wraps from
// them: times from 0 on, no gap of 8 s or more), a time-low word when bits
// 0-11 do, a row word when y does, then the event's column word with its
// polarity.
class Evt3Encoder {
 public:
  void encode(const pltrack::api::Event& e, std::string& out) {
    const auto put = [&](unsigned type, unsigned value) {
      const unsigned w = (type << 12) | value;
      out.push_back(static_cast<char>(w & 0xFF));
      out.push_back(static_cast<char>(w >> 8));
    };
    const unsigned high = static_cast<unsigned>(e.t >> 12) & 0xFFF, low = static_cast<unsigned>(e.t) & 0xFFF;
    if (first_ || high != high_) put(0x8, high);
    if (first_ || high != high_ || low != low_) put(0x6, low);
    if (first_ || e.y != y_) put(0x0, e.y);
    put(0x2, e.x | (e.p ? 0x800u : 0u));
    first_ = false;
    high_ = high;
    low_ = low;
    y_ = e.y;
  }

 private:
  bool first_ = true;
  unsigned high_ = 0, low_ = 0;
  std::uint16_t y_ = 0;
};

void write_packets(const std::string& in, rosbag::Bag& bag, const std::string& topic, std::size_t per_message) {
  pltrack::api::Recording rec(in);
  std::vector<pltrack::api::Event> events;
  Evt3Encoder encoder;
  std::uint32_t seq = 0;
  while (rec.next(events, per_message)) {
    if (events.front().t >= (std::int64_t{1} << 24) && seq == 0) {
      throw pltrack::api::Error(in + ": EVT 3.0 packets are made from recordings whose times start below 16.7 s");
    }
    std::string words;
    for (const pltrack::api::Event& e : events) encoder.encode(e, words);
    event_camera_msgs::EventPacket msg;
    msg.header.seq = seq;
    msg.header.stamp = stamp(events.front().t);
    msg.header.frame_id = "camera";
    msg.width = static_cast<std::uint32_t>(rec.sensor().width);
    msg.height = static_cast<std::uint32_t>(rec.sensor().height);
    msg.seq = seq++;
    msg.time_base = 0;
    msg.encoding = "evt3";
    msg.is_bigendian = false;
    msg.events.assign(words.begin(), words.end());
    bag.write(topic, stamp(events.front().t + 1000000), msg);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5 || argc > 6) {
    std::fprintf(stderr, "usage: pltrack_make_bag IN OUT.bag TYPE TOPIC [EVENTS_PER_MESSAGE]\n");
    return 2;
  }
  const std::string in = argv[1], out = argv[2], type = argv[3], topic = argv[4];
  const std::size_t per = argc == 6 ? std::strtoull(argv[5], nullptr, 10) : 2000;
  try {
    rosbag::Bag bag;
    bag.open(out, rosbag::bagmode::Write);
    bag.setCompression(rosbag::compression::LZ4);
    if (type == "dvs_msgs/EventArray") {
      write_arrays<dvs_msgs::EventArray>(in, bag, topic, per);
    } else if (type == "prophesee_event_msgs/EventArray") {
      write_arrays<prophesee_event_msgs::EventArray>(in, bag, topic, per);
    } else if (type == "event_camera_msgs/EventPacket") {
      write_packets(in, bag, topic, per);
    } else {
      std::fprintf(stderr, "pltrack_make_bag: unknown type %s\n", type.c_str());
      return 2;
    }
    bag.close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pltrack_make_bag: %s\n", e.what());
    return 1;
  }
  return 0;
}
