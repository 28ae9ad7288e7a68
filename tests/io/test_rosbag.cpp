// ROS bag 2.0: bags written by tests/io/bag_writer.hpp (from the shared
// recordings and by hand) decode to the same events as the source, with
// every chunk compression; topic choice; bad bags give clean errors.
#include <gtest/gtest.h>

#include "io/file.hpp"
#include "io/prophesee_header.hpp"
#include "io/rosbag_format.hpp"
#include "tests/io/bag_writer.hpp"
#include "tests/io/io_test_util.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::test {
namespace {

const char* kDvs = "dvs_msgs/EventArray";
const char* kProphesee = "prophesee_event_msgs/EventArray";
const char* kPacket = "event_camera_msgs/EventPacket";

// The events as dvs_msgs/EventArray messages of `per_message` events.
std::string array_bag(const std::vector<Event>& ev, SensorSize s, const std::string& compression,
                      std::size_t per_message = 1000, bool indexed = true, const char* type = kDvs) {
  BagWriter w(compression, 64 * 1024, indexed);
  w.connection(0, "/dvs/events", type);
  for (std::size_t i = 0; i < ev.size(); i += per_message) {
    const std::vector<Event> part(ev.begin() + static_cast<std::ptrdiff_t>(i),
                                  ev.begin() + static_cast<std::ptrdiff_t>(std::min(ev.size(), i + per_message)));
    w.message(0, static_cast<std::uint64_t>(part.front().t) * 1000,
              event_array_msg(static_cast<std::uint32_t>(s.width), static_cast<std::uint32_t>(s.height), part));
  }
  return w.finish();
}

// The EVT 3.0 words of a RAW file, as event_camera_msgs/EventPacket
// messages of `packet_bytes` (even) each.
std::string evt3_bag(const std::string& raw_path, SensorSize s, const std::string& compression, std::size_t packet_bytes) {
  io::InputFile f(raw_path);
  const io::PropheseeHeader h = io::read_prophesee_header(f);
  const std::string words = read_bytes(raw_path).substr(static_cast<std::size_t>(h.data_offset));
  BagWriter w(compression, 256 * 1024);
  w.connection(3, "/event_camera/events", kPacket);
  for (std::size_t i = 0; i < words.size(); i += packet_bytes) {
    w.message(3, i, event_packet_msg(static_cast<std::uint32_t>(s.width), static_cast<std::uint32_t>(s.height),
                                     words.substr(i, packet_bytes)));
  }
  return w.finish();
}

class Compressions : public ::testing::TestWithParam<const char*> {};

// A real DAVIS240C recording (text) through a bag gives its events exactly:
// the README's figures, and every time, coordinate and polarity.
TEST_P(Compressions, DvsBagOfARealRecordingGivesItsEvents) {
  PLTRACK_REQUIRE_DATA("ecd/shapes_rotation.txt");
  TempDir d;
  io::ReaderOptions davis;
  davis.sensor = SensorSize{240, 180};
  const ReadResult text = read_all(data_file("ecd/shapes_rotation.txt"), davis);
  write_bytes(d.file("a.bag"), array_bag(text.events, {240, 180}, GetParam()));
  for (const std::size_t batch : {std::size_t{7}, std::size_t{1000}, kDefaultReadChunk}) {
    const ReadResult r = read_all(d.file("a.bag"), {}, batch);
    EXPECT_EQ(r.format, io::Format::Rosbag);
    EXPECT_EQ(r.sensor, (SensorSize{240, 180}));
    EXPECT_EQ(figures(r.events), (Figures{20000, 8560, 2415079, 2219157}));
    EXPECT_EQ(r.events, text.events) << "batch " << batch;
  }
}

// A Prophesee Gen4.1 EVT 3.0 recording, split into EventPacket messages
// (the word stream continues across packets), gives the RAW file's events.
TEST_P(Compressions, EventPacketBagOfARealRecordingGivesItsEvents) {
  PLTRACK_REQUIRE_DATA("gen4_street_evt3.raw");
  TempDir d;
  const ReadResult raw = read_all(data_file("gen4_street_evt3.raw"));
  write_bytes(d.file("a.bag"), evt3_bag(data_file("gen4_street_evt3.raw"), {1280, 720}, GetParam(), 4094));
  for (const std::size_t batch : {std::size_t{5}, kDefaultReadChunk}) {
    const ReadResult r = read_all(d.file("a.bag"), {}, batch);
    EXPECT_EQ(r.sensor, (SensorSize{1280, 720}));
    EXPECT_EQ(figures(r.events), (Figures{219596, 115532, 159113225, 85638051}));
    EXPECT_EQ(r.events, raw.events) << "batch " << batch;
  }
}

INSTANTIATE_TEST_SUITE_P(Chunks, Compressions, ::testing::Values("none", "lz4", "bz2"));

// ROS time (secs, nsecs) -> microseconds, nanoseconds rounded half up.
TEST(Rosbag, PropheseeEventArrayTimesRoundHalfUp) {
  TempDir d;
  BagWriter w;
  w.connection(0, "/prophesee/camera/cd_events_buffer", kProphesee);
  const std::vector<Event> ev = {{0, 1, 2, 1}, {0, 3, 4, 0}, {0, 5, 6, 1}, {0, 7, 8, 1}};
  w.message(0, 0, event_array_msg(640, 480, ev, {1499, 1500, 5000000999999, 5000001000500}));
  write_bytes(d.file("p.bag"), w.finish());
  const ReadResult r = read_all(d.file("p.bag"));
  EXPECT_EQ(r.sensor, (SensorSize{640, 480}));
  ASSERT_EQ(r.events.size(), 4u);
  EXPECT_EQ(r.events[0], (Event{1, 1, 2, 1}));
  EXPECT_EQ(r.events[1], (Event{2, 3, 4, 0}));
  EXPECT_EQ(r.events[2], (Event{5000001000, 5, 6, 1}));
  EXPECT_EQ(r.events[3], (Event{5000001001, 7, 8, 1}));
}

// Two event topics and one other: the first event topic by connection ID
// (the index knows them all before any chunk), or --topic.
std::string two_topic_bag(bool indexed) {
  BagWriter w("lz4", 4096, indexed);
  w.connection(0, "/imu", "sensor_msgs/Imu");
  w.connection(1, "/cam1/events", kDvs);
  w.connection(2, "/cam0/events", kDvs);
  w.message(0, 0, "imu bytes");
  w.message(2, 0, event_array_msg(20, 10, {{5, 2, 2, 1}}));  // appears first in the file
  w.message(1, 0, event_array_msg(30, 20, {{7, 1, 1, 0}, {8, 2, 2, 1}}));
  return w.finish();
}

TEST(Rosbag, FirstEventTopicByDefaultOrTheNamedOne) {
  TempDir d;
  write_bytes(d.file("indexed.bag"), two_topic_bag(true));
  write_bytes(d.file("cut.bag"), two_topic_bag(false));
  const ReadResult by_id = read_all(d.file("indexed.bag"));
  EXPECT_EQ(by_id.sensor, (SensorSize{30, 20}));
  EXPECT_EQ(by_id.events, (std::vector<Event>{{7, 1, 1, 0}, {8, 2, 2, 1}}));
  // Without an index (or on a pipe), connections count in order of appearance.
  const ReadResult in_order = read_all(d.file("cut.bag"));
  EXPECT_EQ(in_order.events, (std::vector<Event>{{5, 2, 2, 1}}));
  io::ReaderOptions o;
  o.topic = "/cam0/events";
  for (const char* f : {"indexed.bag", "cut.bag"}) {
    const ReadResult named = read_all(d.file(f), o);
    EXPECT_EQ(named.sensor, (SensorSize{20, 10})) << f;
    EXPECT_EQ(named.events, (std::vector<Event>{{5, 2, 2, 1}})) << f;
  }
}

TEST(Rosbag, ListsTopicsWithMessageCounts) {
  TempDir d;
  write_bytes(d.file("a.bag"), two_topic_bag(true));
  auto r = io::open_events(d.file("a.bag"));
  EventBatch b;
  while (r->next_batch(b, 100)) {
  }
  const auto topics = io::bag_topics(*r);
  ASSERT_TRUE(topics);
  ASSERT_EQ(topics->size(), 3u);
  EXPECT_EQ((*topics)[0].topic, "/imu");
  EXPECT_FALSE((*topics)[0].events);
  EXPECT_EQ((*topics)[1].topic, "/cam1/events");
  EXPECT_TRUE((*topics)[1].selected);
  EXPECT_FALSE((*topics)[2].selected);
  for (const auto& t : *topics) EXPECT_EQ(t.messages, 1u) << t.topic;
}

TEST(Rosbag, WrongTopicsAreErrors) {
  TempDir d;
  write_bytes(d.file("a.bag"), two_topic_bag(true));
  write_bytes(d.file("cut.bag"), two_topic_bag(false));
  io::ReaderOptions o;
  o.topic = "/nope";
  expect_read_error(d.file("a.bag"), {"no topic /nope", "/cam0/events (dvs_msgs/EventArray)", "/imu"}, o);
  expect_read_error(d.file("cut.bag"), {"no topic /nope", "/cam1/events"}, o);
  o.topic = "/imu";
  expect_read_error(d.file("a.bag"), {"topic /imu has type sensor_msgs/Imu, not an event message"}, o);
  BagWriter w;
  w.connection(0, "/imu", "sensor_msgs/Imu");
  w.message(0, 0, "x");
  write_bytes(d.file("imu.bag"), w.finish());
  expect_read_error(d.file("imu.bag"), {"no event topic", "/imu (sensor_msgs/Imu)"});
}

TEST(Rosbag, SensorSizeFromTheFirstMessageOrTheOption) {
  TempDir d;
  BagWriter w;
  w.connection(0, "/e", kDvs);
  w.message(0, 0, event_array_msg(0, 0, {{1, 5, 5, 1}}));
  write_bytes(d.file("a.bag"), w.finish());
  expect_read_error(d.file("a.bag"), {"gives sensor size 0x0", "--sensor"});
  io::ReaderOptions o;
  o.sensor = SensorSize{10, 10};
  EXPECT_EQ(read_all(d.file("a.bag"), o).events.size(), 1u);
  BagWriter empty;
  empty.connection(0, "/e", kDvs);
  write_bytes(d.file("empty.bag"), empty.finish());
  expect_read_error(d.file("empty.bag"), {"topic /e has no messages"});
  EXPECT_TRUE(read_all(d.file("empty.bag"), o).events.empty());
}

// An uncompressed chunk: errors name the event's byte in the file.
TEST(Rosbag, EventErrorsNameTheirByte) {
  TempDir d;
  BagWriter w;
  w.connection(0, "/e", kDvs);
  w.message(0, 0, event_array_msg(10, 10, {{1, 5, 5, 1}, {2, 10, 5, 1}}));
  const std::string bag = w.finish();
  // The second event's record: x = 10 as uint16 followed by y = 5.
  const std::size_t second = bag.find(u16(10) + u16(5) + ros_time_ns(2000));
  ASSERT_NE(second, std::string::npos);
  write_bytes(d.file("a.bag"), bag);
  expect_read_error(d.file("a.bag"), {"byte " + std::to_string(second) + ": event at (10, 5) is outside the 10x10 sensor"});
  io::ReaderOptions drop;
  drop.drop_invalid = true;
  const ReadResult r = read_all(d.file("a.bag"), drop);
  EXPECT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.counts.dropped_outside, 1u);
  // In a compressed chunk: the chunk's byte and the offset inside it.
  BagWriter z("lz4");
  z.connection(0, "/e", kDvs);
  z.message(0, 0, event_array_msg(10, 10, {{2, 1, 1, 1}, {1, 1, 1, 1}}));
  write_bytes(d.file("z.bag"), z.finish());
  expect_read_error(d.file("z.bag"), {"byte 4109 (lz4 chunk), byte ", "of its decompressed data", "goes backwards"});
}

TEST(Rosbag, BadBagsGiveCleanErrors) {
  TempDir d;
  const std::vector<Event> ev = {{1, 1, 1, 1}, {2, 2, 2, 0}, {3, 3, 3, 1}};
  const std::string good = array_bag(ev, {10, 10}, "none", 1);
  auto bad = [&](const std::string& name, const std::string& bytes, std::initializer_list<std::string> parts) {
    write_bytes(d.file(name), bytes);
    expect_read_error(d.file(name), parts);
  };
  bad("v12.bag", "#ROSBAG V1.2\nxxxx", {"byte 0", "ROS bag version 1.2"});
  bad("noheader.bag", "#ROSBAG V2.0\n", {"byte 13", "no bag header record"});
  std::string s = good;
  s.replace(s.find("compression=none"), 16, "compression=zip4");
  bad("zip.bag", s, {"byte 4109", "chunk compression \"zip4\""});
  s = good;
  for (std::size_t at; (at = s.find("type=dvs_msgs/EventArray")) != std::string::npos;) s.replace(at + 5, 3, "xxx");
  bad("type.bag", s, {"no event topic", "xxx_msgs/EventArray"});
  // A message on a connection the bag never declared.
  BagWriter w;
  w.connection(0, "/e", kDvs);
  w.message(0, 0, event_array_msg(10, 10, ev));
  s = w.finish();
  s.replace(s.find("conn=" + u32(0), s.find("op=" + u8(2))), 9, "conn=" + u32(9));
  bad("conn.bag", s, {"message on connection 9 before its connection record"});
  // EventPacket encodings other than evt3, and a message shorter than it says.
  BagWriter m;
  m.connection(0, "/e", kPacket);
  m.message(0, 0, event_packet_msg(10, 10, std::string(8, '\0'), "mono"));
  bad("mono.bag", m.finish(), {"EventPacket encoding \"mono\" (only evt3"});
  BagWriter c;
  c.connection(0, "/e", kDvs);
  c.message(0, 0, event_array_msg(10, 10, ev).substr(0, 40));
  bad("cut.bag", c.finish(), {"does not hold its 3 events"});
}

// Every cut of a bag (none / lz4 / bz2) and every flipped byte of a small
// one: events, or an InputError naming the file; never a crash or another
// exception (the sanitizer build checks memory on the same cases).
TEST(Rosbag, EveryTruncationAndCorruptionIsCleanlyHandled) {
  TempDir d;
  const std::vector<Event> ev = {{1, 1, 1, 1}, {2, 2, 2, 0}, {3, 3, 3, 1}, {4, 4, 4, 1}};
  int errors = 0;
  for (const char* comp : {"none", "lz4", "bz2"}) {
    const std::string good = array_bag(ev, {10, 10}, comp, 2);
    // Every cut in the magic, then a spread of them (each read is a file write).
    for (std::size_t n = 0; n < good.size(); n += n < 14 ? 1 : 1 + n % 37) {
      write_bytes(d.file("t.bag"), good.substr(0, n));
      try {
        read_all(d.file("t.bag"));
      } catch (const io::InputError& e) {
        ++errors;
        EXPECT_EQ(std::string(e.what()).rfind(d.file("t.bag") + ": ", 0), 0u) << e.what();
      }
    }
    for (std::size_t i = 4100; i < good.size(); i += 1 + i % 5) {
      std::string s = good;
      s[i] = static_cast<char>(s[i] ^ 0x5A);
      write_bytes(d.file("f.bag"), s);
      try {
        read_all(d.file("f.bag"));
      } catch (const io::InputError& e) {
        ++errors;
        EXPECT_EQ(std::string(e.what()).rfind(d.file("f.bag") + ": ", 0), 0u) << e.what();
      }
    }
  }
  EXPECT_GT(errors, 100);
}

}  // namespace
}  // namespace pltrack::test
