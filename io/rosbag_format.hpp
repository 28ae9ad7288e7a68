// ROS1 bag files (format 2.0), read natively (no ROS installation):
//   "#ROSBAG V2.0\n", then records: uint32 header_len, header (fields:
//   uint32 len, "name=value"), uint32 data_len, data. Ops (header field "op"):
//   0x03 bag header (index_pos), 0x05 chunk (compression "none" / "bz2" /
//   "lz4" (LZ4 frame format), size = uncompressed bytes; its data holds
//   connection and message records), 0x07 connection (conn, topic; data:
//   type, md5sum, message_definition), 0x02 message data (conn, time),
//   0x04 index data and 0x06 chunk info (skipped).
// Event topics, messages ROS1-serialized (little-endian, packed):
//   dvs_msgs/EventArray, prophesee_event_msgs/EventArray: Header (uint32 seq,
//     time stamp, string frame_id), uint32 height, uint32 width, Event[]
//     (uint16 x, uint16 y, time ts (uint32 secs, uint32 nsecs), bool polarity);
//     t = secs * 10^6 + nsecs / 1000 rounded half up (microseconds).
//   event_camera_msgs/EventPacket: Header, uint32 height, uint32 width,
//     uint64 seq, uint64 time_base, string encoding, bool is_bigendian,
//     uint8[] events. Encoding "evt3" only: the payloads of all packets are
//     one EVT 3.0 word stream (io/evt3_decoder.hpp), t = sensor time in us.
// The topic: ReaderOptions::topic, else the first event topic (the lowest
// connection ID; from the index at the end of the file when the file has
// one, else in the order connections appear, as on stdin). The sensor size
// comes from the topic's first message (--sensor overrides it). Messages are
// read in file order. Errors name the byte of the file, or for compressed
// chunks the chunk's byte and the byte inside its decompressed data.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/reader.hpp"

namespace pltrack::io {

inline constexpr char kRosbagMagic[] = "#ROSBAG V2.0\n";
inline constexpr std::size_t kRosbagMagicBytes = 13;

std::unique_ptr<EventReader> open_rosbag_reader(const std::string& path, const ReaderOptions& options);

struct BagTopic {
  std::string topic;
  std::string type;
  std::uint64_t messages = 0;  // message records read so far
  bool events = false;         // one of the three event message types
  bool selected = false;       // the topic the reader reads
};

// The topics a bag reader has seen so far, by connection ID (all of them
// once it has read to the end, or from the index); nullopt if `reader` is
// not a bag reader.
std::optional<std::vector<BagTopic>> bag_topics(const EventReader& reader);

}  // namespace pltrack::io
