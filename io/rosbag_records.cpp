#include "io/rosbag_records.hpp"

#include <bzlib.h>

namespace pltrack::io::rosbag {

Kind kind_of(std::string_view type) {
  if (type == "dvs_msgs/EventArray" || type == "prophesee_event_msgs/EventArray") return Kind::EventArray;
  if (type == "event_camera_msgs/EventPacket") return Kind::EventPacket;
  return Kind::None;
}

std::optional<std::string> parse_fields(const std::uint8_t* p, std::size_t n, std::vector<Field>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < n) {
    if (n - i < 4) return "header field length cut off";
    const std::uint64_t len = le(p + i, 4);
    i += 4;
    if (len > n - i) return "header field of " + std::to_string(len) + " bytes overruns the header";
    const std::string_view f(reinterpret_cast<const char*>(p + i), static_cast<std::size_t>(len));
    i += static_cast<std::size_t>(len);
    const std::size_t eq = f.find('=');
    if (eq == std::string_view::npos) return "header field without '='";
    out.push_back(Field{f.substr(0, eq), f.substr(eq + 1)});
  }
  return std::nullopt;
}

const Field* find_field(const std::vector<Field>& fields, std::string_view name) {
  for (const Field& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::optional<std::string> bz2_decompress(const std::uint8_t* src, std::size_t n, std::vector<std::uint8_t>& out,
                                          std::size_t size) {
  out.resize(size);
  bz_stream s{};
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) return "bz2: cannot initialise the decoder";
  s.next_in = const_cast<char*>(reinterpret_cast<const char*>(src));
  s.avail_in = static_cast<unsigned>(n);
  s.next_out = reinterpret_cast<char*>(out.data());
  s.avail_out = static_cast<unsigned>(size);
  int rc = BZ_OK;
  for (;;) {
    const unsigned in_before = s.avail_in, out_before = s.avail_out;
    rc = BZ2_bzDecompress(&s);
    if (rc != BZ_OK) break;
    if (s.avail_in == in_before && s.avail_out == out_before) break;  // no progress: truncated or oversized
  }
  const unsigned in_left = s.avail_in, out_left = s.avail_out;
  BZ2_bzDecompressEnd(&s);
  if (rc == BZ_STREAM_END) {
    if (out_left != 0) return "bz2 data decompresses to fewer bytes than the chunk's size field";
    if (in_left != 0) return "bytes after the end of the bz2 stream";
    return std::nullopt;
  }
  if (rc == BZ_OK) return out_left == 0 ? "bz2 data larger than the chunk's size field" : "truncated bz2 data";
  return "corrupt bz2 data (libbz2 error " + std::to_string(rc) + ")";
}

}  // namespace pltrack::io::rosbag
