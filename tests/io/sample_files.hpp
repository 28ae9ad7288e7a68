// Builders of small hand-made event files in the camera formats (EVT 2.0,
// EVT 3.0, AEDAT 4.0), byte by byte from the format descriptions in
// io/evt2_format.hpp, io/evt3_format.hpp and io/aedat4_format.hpp.
// Used by the tests (valid and corrupt files) and the fuzz seed generator.
#pragma once

#include <lz4frame.h>
#include <zstd.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace pltrack::sample {

inline void put_le(std::string& s, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) s += static_cast<char>((v >> (8 * i)) & 0xFF);
}

// ---- EVT 2.0 ----
struct Evt2 {
  std::string bytes;
  explicit Evt2(const std::string& header = "% evt 2.0\n% geometry 640x480\n") : bytes(header) {}
  Evt2& word(std::uint32_t w) { return put_le(bytes, w, 4), *this; }
  // time bits 33..6
  Evt2& time_high(std::uint64_t t_us) { return word((0x8u << 28) | static_cast<std::uint32_t>((t_us >> 6) & 0x0FFFFFFF)); }
  // a CD event at absolute time t_us (its 6 LSB)
  Evt2& cd(std::uint64_t t_us, unsigned x, unsigned y, unsigned p) {
    return word(((p ? 0x1u : 0x0u) << 28) | (static_cast<std::uint32_t>(t_us & 0x3F) << 22) | ((x & 0x7FF) << 11) |
                (y & 0x7FF));
  }
};

// ---- EVT 3.0 ----
struct Evt3 {
  std::string bytes;
  explicit Evt3(const std::string& header = "% evt 3.0\n% geometry 1280x720\n") : bytes(header) {}
  Evt3& word(std::uint16_t w) { return put_le(bytes, w, 2), *this; }
  Evt3& time_high(unsigned h) { return word(static_cast<std::uint16_t>(0x8000 | (h & 0xFFF))); }
  Evt3& time_low(unsigned l) { return word(static_cast<std::uint16_t>(0x6000 | (l & 0xFFF))); }
  Evt3& time(std::uint32_t t24) { return time_high(t24 >> 12).time_low(t24 & 0xFFF); }
  Evt3& addr_y(unsigned y) { return word(static_cast<std::uint16_t>(0x0000 | (y & 0x7FF))); }
  Evt3& addr_x(unsigned x, unsigned p) { return word(static_cast<std::uint16_t>(0x2000 | (p ? 0x800 : 0) | (x & 0x7FF))); }
  Evt3& base_x(unsigned x, unsigned p) { return word(static_cast<std::uint16_t>(0x3000 | (p ? 0x800 : 0) | (x & 0x7FF))); }
  Evt3& vect12(unsigned mask) { return word(static_cast<std::uint16_t>(0x4000 | (mask & 0xFFF))); }
  Evt3& vect8(unsigned mask) { return word(static_cast<std::uint16_t>(0x5000 | (mask & 0xFF))); }
};

// ---- AEDAT 4.0 ----
struct AedatEvent {
  std::int64_t t;
  std::int16_t x, y;
  bool on;
};

struct AedatStream {
  int id;
  std::string type;  // "EVTS", "FRME", ...
  int size_x = -1;   // -1: attribute left out
  int size_y = -1;
};

inline std::string aedat_info_xml(const std::vector<AedatStream>& streams) {
  std::string x = "<dv version=\"2.0\">\n    <node name=\"outInfo\" path=\"/mainloop/Recorder/outInfo/\">\n";
  for (const auto& s : streams) {
    const std::string id = std::to_string(s.id);
    x += "        <node name=\"" + id + "\" path=\"/mainloop/Recorder/outInfo/" + id + "/\">\n";
    x += "            <attr key=\"compression\" type=\"string\">LZ4</attr>\n";
    x += "            <attr key=\"typeIdentifier\" type=\"string\">" + s.type + "</attr>\n";
    x += "            <node name=\"info\" path=\"/mainloop/Recorder/outInfo/" + id + "/info/\">\n";
    if (s.size_x >= 0) x += "                <attr key=\"sizeX\" type=\"int\">" + std::to_string(s.size_x) + "</attr>\n";
    if (s.size_y >= 0) x += "                <attr key=\"sizeY\" type=\"int\">" + std::to_string(s.size_y) + "</attr>\n";
    x += "            </node>\n        </node>\n";
  }
  return x + "    </node>\n</dv>\n";
}

// The IOHeader FlatBuffer (without its int32 size).
inline std::string aedat_io_header(int compression, std::int64_t data_table, const std::string& info) {
  std::string b;
  put_le(b, 24, 4);        // root table at 24
  b += "IOHE";             // file identifier
  put_le(b, 10, 2);        // vtable at 8: 10 bytes
  put_le(b, 20, 2);        // table size
  put_le(b, 4, 2);         // compression at +4
  put_le(b, 8, 2);         // dataTablePosition at +8
  put_le(b, 16, 2);        // infoNode at +16
  b.append(6, '\0');       // pad to 24
  put_le(b, 24 - 8, 4);    // table: soffset to the vtable
  put_le(b, static_cast<std::uint32_t>(compression), 4);
  put_le(b, static_cast<std::uint64_t>(data_table), 8);
  put_le(b, 4, 4);         // uoffset to the string right after
  put_le(b, info.size(), 4);
  b += info;
  b += '\0';
  while (b.size() % 4) b += '\0';
  return b;
}

// A size-prefixed EventPacket FlatBuffer (uncompressed).
inline std::string aedat_event_packet(const std::vector<AedatEvent>& events) {
  std::string b;
  put_le(b, 16, 4);      // root table at 16
  b += "EVTS";
  put_le(b, 6, 2);       // vtable at 8: 6 bytes
  put_le(b, 8, 2);       // table size
  put_le(b, 4, 2);       // elements at +4
  b.append(2, '\0');     // pad to 16
  put_le(b, 16 - 8, 4);  // table: soffset to the vtable
  put_le(b, 4, 4);       // uoffset to the vector right after
  put_le(b, events.size(), 4);
  for (const auto& e : events) {
    put_le(b, static_cast<std::uint64_t>(e.t), 8);
    put_le(b, static_cast<std::uint16_t>(e.x), 2);
    put_le(b, static_cast<std::uint16_t>(e.y), 2);
    b += static_cast<char>(e.on ? 1 : 0);
    b.append(3, '\0');
  }
  std::string out;
  put_le(out, b.size(), 4);
  return out + b;
}

// compression: 0 none, 1 LZ4, 2 LZ4_HIGH, 3 ZSTD, 4 ZSTD_HIGH (libraries, not hand-made).
inline std::string aedat_compress(int compression, const std::string& plain) {
  if (compression == 0) return plain;
  std::string out;
  if (compression == 1 || compression == 2) {
    LZ4F_preferences_t prefs{};
    prefs.compressionLevel = compression == 2 ? 9 : 0;
    out.resize(LZ4F_compressFrameBound(plain.size(), &prefs));
    const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), plain.data(), plain.size(), &prefs);
    if (LZ4F_isError(n)) throw std::runtime_error("LZ4F_compressFrame failed");
    out.resize(n);
  } else {
    out.resize(ZSTD_compressBound(plain.size()));
    const std::size_t n = ZSTD_compress(out.data(), out.size(), plain.data(), plain.size(), compression == 4 ? 19 : 3);
    if (ZSTD_isError(n)) throw std::runtime_error("ZSTD_compress failed");
    out.resize(n);
  }
  return out;
}

struct AedatPacket {
  int stream;
  std::string payload;  // already compressed as the file says
};

inline std::string aedat_packet_bytes(const AedatPacket& p) {
  std::string s;
  put_le(s, static_cast<std::uint32_t>(p.stream), 4);
  put_le(s, p.payload.size(), 4);
  return s + p.payload;
}

// A whole file. with_data_table: a (fake, unread) data table at the end
// whose position the header names; otherwise the position is -1.
inline std::string aedat_file(int compression, const std::vector<AedatStream>& streams,
                              const std::vector<AedatPacket>& packets, bool with_data_table = true) {
  std::string body;
  for (const auto& p : packets) body += aedat_packet_bytes(p);
  const std::string info = aedat_info_xml(streams);
  // The header's size does not depend on the data table position.
  const std::size_t header_size = aedat_io_header(compression, -1, info).size();
  const std::int64_t table_pos = with_data_table ? static_cast<std::int64_t>(14 + 4 + header_size + body.size()) : -1;
  const std::string header = aedat_io_header(compression, table_pos, info);
  std::string file = "#!AER-DAT4.0\r\n";
  put_le(file, header.size(), 4);
  file += header + body;
  if (with_data_table) file += aedat_compress(compression, "data table: not read by pltrack");
  return file;
}

// The usual layout: events on stream 0 (346x260), frames on stream 1.
inline std::string aedat_simple(int compression, const std::vector<std::vector<AedatEvent>>& event_packets) {
  std::vector<AedatPacket> packets;
  for (const auto& ev : event_packets) {
    packets.push_back({1, aedat_compress(compression, "not a real frame packet")});
    packets.push_back({0, aedat_compress(compression, aedat_event_packet(ev))});
  }
  return aedat_file(compression, {{0, "EVTS", 346, 260}, {1, "FRME", 346, 260}}, packets);
}

}  // namespace pltrack::sample
