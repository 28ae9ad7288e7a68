// The record layer of ROS1 bags (format 2.0; io/rosbag_format.hpp has the
// layout): record header fields, the event message types, bz2 chunks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pltrack::io::rosbag {

// Bounds against garbage: real headers are a few hundred bytes, chunks
// (768 KiB by default in rosbag) and messages a few MiB.
constexpr std::uint32_t kMaxHeaderBytes = 1u << 20;
constexpr std::uint64_t kMaxDataBytes = std::uint64_t{1} << 28;
constexpr std::size_t kEventBytes = 13;  // uint16 x, uint16 y, uint32 secs, uint32 nsecs, uint8 polarity

enum Op : std::uint8_t { kMessage = 0x02, kBagHeader = 0x03, kIndex = 0x04, kChunk = 0x05, kChunkInfo = 0x06, kConnection = 0x07 };

// The event message types pltrack reads.
enum class Kind { None, EventArray, EventPacket };
Kind kind_of(std::string_view type);

// A little-endian unsigned integer of `bytes` bytes.
inline std::uint64_t le(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  return v;
}

struct Field {
  std::string_view name;
  std::string_view value;
};

// A record header's fields (uint32 len, "name=value"); an error text if malformed.
std::optional<std::string> parse_fields(const std::uint8_t* p, std::size_t n, std::vector<Field>& out);
const Field* find_field(const std::vector<Field>& fields, std::string_view name);

// Decompresses a whole bz2 stream of `n` bytes into exactly `size` bytes; an error text if it does not.
std::optional<std::string> bz2_decompress(const std::uint8_t* src, std::size_t n, std::vector<std::uint8_t>& out,
                                          std::size_t size);

}  // namespace pltrack::io::rosbag
