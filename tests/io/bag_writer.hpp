// A small ROS bag 2.0 writer for the tests, byte by byte from the format
// (io/rosbag_format.hpp): bag header, chunks (none / lz4 frame / bz2) holding
// connection and message records, index data after each chunk, and the
// index (connections, chunk infos) at index_pos. Also the ROS1 serialization
// of the three event message types.
#pragma once

#include <bzlib.h>
#include <lz4frame.h>

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/events.hpp"

namespace pltrack::test {

inline std::string le_bytes(std::uint64_t v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += static_cast<char>((v >> (8 * i)) & 0xFF);
  return s;
}
inline std::string u8(std::uint64_t v) { return le_bytes(v, 1); }
inline std::string u16(std::uint64_t v) { return le_bytes(v, 2); }
inline std::string u32(std::uint64_t v) { return le_bytes(v, 4); }
inline std::string u64(std::uint64_t v) { return le_bytes(v, 8); }
inline std::string ros_string(const std::string& s) { return u32(s.size()) + s; }
// ROS time: uint32 secs, uint32 nsecs.
inline std::string ros_time_ns(std::uint64_t ns) { return u32(ns / 1000000000) + u32(ns % 1000000000); }

using BagFields = std::vector<std::pair<std::string, std::string>>;

inline std::string bag_fields(const BagFields& fields) {
  std::string h;
  for (const auto& [k, v] : fields) h += u32(k.size() + 1 + v.size()) + k + "=" + v;
  return h;
}

inline std::string bag_record(const BagFields& fields, const std::string& data) {
  const std::string h = bag_fields(fields);
  return u32(h.size()) + h + u32(data.size()) + data;
}

// std_msgs/Header.
inline std::string ros_header(std::uint32_t seq, std::uint64_t stamp_ns, const std::string& frame = "cam") {
  return u32(seq) + ros_time_ns(stamp_ns) + ros_string(frame);
}

// dvs_msgs/EventArray or prophesee_event_msgs/EventArray; `ns` gives each
// event's time in nanoseconds (default: its microseconds * 1000).
inline std::string event_array_msg(std::uint32_t width, std::uint32_t height, const std::vector<Event>& events,
                                   const std::vector<std::uint64_t>& ns = {}) {
  std::string m = ros_header(0, events.empty() ? 0 : static_cast<std::uint64_t>(events.front().t) * 1000);
  m += u32(height) + u32(width) + u32(events.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    m += u16(e.x) + u16(e.y) + ros_time_ns(ns.empty() ? static_cast<std::uint64_t>(e.t) * 1000 : ns[i]) + u8(e.p);
  }
  return m;
}

// event_camera_msgs/EventPacket.
inline std::string event_packet_msg(std::uint32_t width, std::uint32_t height, const std::string& payload,
                                    const std::string& encoding = "evt3", std::uint8_t big_endian = 0) {
  return ros_header(0, 0) + u32(height) + u32(width) + u64(0) + u64(0) + ros_string(encoding) + u8(big_endian) +
         ros_string(payload);
}

class BagWriter {
 public:
  // compression: "none", "lz4" or "bz2"; a chunk is closed once it holds
  // chunk_bytes; indexed = false writes index_pos 0 and no index (a bag
  // whose recording was cut off).
  explicit BagWriter(std::string compression = "none", std::size_t chunk_bytes = 4096, bool indexed = true)
      : compression_(std::move(compression)), chunk_bytes_(chunk_bytes), indexed_(indexed) {}

  void connection(std::uint32_t id, const std::string& topic, const std::string& type) {
    conns_[id] = {topic, type};
  }

  void message(std::uint32_t conn, std::uint64_t time_ns, const std::string& data) {
    if (!in_chunk_.count(conn)) {
      chunk_ += connection_record(conn);
      in_chunk_[conn] = 0;
    }
    ++in_chunk_[conn];
    chunk_ += bag_record({{"op", u8(0x02)}, {"conn", u32(conn)}, {"time", ros_time_ns(time_ns)}}, data);
    if (chunk_.size() >= chunk_bytes_) close_chunk();
  }

  std::string finish() {
    close_chunk();
    const std::uint64_t index_pos = indexed_ ? 13 + 4096 + body_.size() : 0;
    std::string index;
    if (indexed_) {
      for (const auto& [id, c] : conns_) index += connection_record(id);
      for (const auto& [pos, counts] : chunk_infos_) {
        std::string data;
        for (const auto& [conn, n] : counts) data += u32(conn) + u32(n);
        index += bag_record({{"op", u8(0x06)}, {"ver", u32(1)}, {"chunk_pos", u64(pos)}, {"start_time", u64(0)},
                             {"end_time", u64(0)}, {"count", u32(counts.size())}},
                            data);
      }
    }
    // The bag header record, padded to 4096 bytes as rosbag does.
    const BagFields fields = {{"op", u8(0x03)}, {"index_pos", u64(index_pos)}, {"conn_count", u32(conns_.size())},
                              {"chunk_count", u32(chunk_infos_.size())}};
    const std::size_t fixed = 4 + bag_fields(fields).size() + 4;
    const std::string header = bag_record(fields, std::string(4096 - fixed, ' '));
    return std::string("#ROSBAG V2.0\n") + header + body_ + index;
  }

 private:
  std::string connection_record(std::uint32_t id) const {
    const auto& c = conns_.at(id);
    return bag_record({{"op", u8(0x07)}, {"conn", u32(id)}, {"topic", c.first}},
                      bag_fields({{"topic", c.first}, {"type", c.second}, {"md5sum", std::string(32, '0')},
                                  {"message_definition", "# test"}}));
  }

  void close_chunk() {
    if (chunk_.empty()) return;
    const std::uint64_t pos = 13 + 4096 + body_.size();
    body_ += bag_record({{"op", u8(0x05)}, {"compression", compression_}, {"size", u32(chunk_.size())}}, compress(chunk_));
    for (const auto& [conn, n] : in_chunk_) {
      body_ += bag_record({{"op", u8(0x04)}, {"ver", u32(1)}, {"conn", u32(conn)}, {"count", u32(n)}},
                          std::string(12 * n, '\0'));
    }
    chunk_infos_.emplace_back(pos, in_chunk_);
    chunk_.clear();
    in_chunk_.clear();
  }

  std::string compress(const std::string& s) const {
    if (compression_ == "lz4") {
      std::string out(LZ4F_compressFrameBound(s.size(), nullptr), '\0');
      const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), s.data(), s.size(), nullptr);
      if (LZ4F_isError(n)) throw std::runtime_error("lz4 compression failed");
      out.resize(n);
      return out;
    }
    if (compression_ == "bz2") {
      std::string out(s.size() + s.size() / 100 + 600, '\0');
      unsigned n = static_cast<unsigned>(out.size());
      if (BZ2_bzBuffToBuffCompress(out.data(), &n, const_cast<char*>(s.data()), static_cast<unsigned>(s.size()), 9, 0, 0) !=
          BZ_OK) {
        throw std::runtime_error("bz2 compression failed");
      }
      out.resize(n);
      return out;
    }
    return s;
  }

  std::string compression_;
  std::size_t chunk_bytes_;
  bool indexed_;
  std::map<std::uint32_t, std::pair<std::string, std::string>> conns_;
  std::string chunk_;
  std::map<std::uint32_t, std::uint32_t> in_chunk_;  // messages per connection in the open chunk
  std::vector<std::pair<std::uint64_t, std::map<std::uint32_t, std::uint32_t>>> chunk_infos_;
  std::string body_;
};

}  // namespace pltrack::test
