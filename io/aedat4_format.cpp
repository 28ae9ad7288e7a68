#include "io/aedat4_format.hpp"

#include <charconv>
#include <cstring>
#include <map>
#include <vector>

#include "io/decompress.hpp"
#include "io/file_reader.hpp"
#include "io/flatbuffer.hpp"

namespace pltrack::io {
namespace {

std::int64_t get_le_signed(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  if (bytes < 8 && (v >> (8 * bytes - 1)) != 0) v |= ~std::uint64_t{0} << (8 * bytes);  // sign extend
  return static_cast<std::int64_t>(v);
}

enum class Compression { None = 0, Lz4 = 1, Lz4High = 2, Zstd = 3, ZstdHigh = 4 };

struct StreamInfo {
  std::string type;
  int size_x = -1;
  int size_y = -1;
};

// The stream list from the IOHeader's info node: a tiny tag scanner for the
// XML subset DV writes (<dv>, <node name=...>, <attr key=... type=...>v</attr>).
// Returns an error text for malformed XML.
std::optional<std::string> parse_streams(std::string_view xml, std::map<int, StreamInfo>& streams) {
  std::vector<std::string> stack;
  auto attribute = [](std::string_view tag, std::string_view name) -> std::optional<std::string_view> {
    std::size_t pos = 0;
    while ((pos = tag.find(name, pos)) != std::string_view::npos) {
      const bool word_start = pos == 0 || tag[pos - 1] == ' ' || tag[pos - 1] == '\t' || tag[pos - 1] == '\n';
      const std::size_t eq = pos + name.size();
      if (word_start && eq + 1 < tag.size() && tag[eq] == '=' && tag[eq + 1] == '"') {
        const std::size_t end = tag.find('"', eq + 2);
        if (end == std::string_view::npos) return std::nullopt;
        return tag.substr(eq + 2, end - eq - 2);
      }
      pos = eq;
    }
    return std::nullopt;
  };
  auto to_int = [](std::string_view s, int& out) {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && p == s.data() + s.size();
  };
  std::size_t pos = 0;
  while ((pos = xml.find('<', pos)) != std::string_view::npos) {
    if (xml.compare(pos, 4, "<!--") == 0) {
      const std::size_t end = xml.find("-->", pos);
      if (end == std::string_view::npos) return "unterminated XML comment";
      pos = end + 3;
      continue;
    }
    const std::size_t close = xml.find('>', pos);
    if (close == std::string_view::npos) return "unterminated XML tag";
    const std::string_view tag = xml.substr(pos + 1, close - pos - 1);
    pos = close + 1;
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
    const bool self_closing = tag.back() == '/';
    if (tag.compare(0, 5, "/node") == 0) {
      if (stack.empty()) return "unbalanced </node>";
      stack.pop_back();
    } else if (tag.compare(0, 5, "node ") == 0 || tag == "node") {
      if (self_closing) continue;
      if (stack.size() > 64) return "XML nested too deeply";
      stack.emplace_back(attribute(tag, "name").value_or(""));
    } else if (tag.compare(0, 5, "attr ") == 0 && !self_closing) {
      const std::size_t end = xml.find("</attr>", pos);
      if (end == std::string_view::npos) return "unterminated <attr>";
      const std::string_view value = xml.substr(pos, end - pos);
      pos = end + 7;
      const std::string_view key = attribute(tag, "key").value_or("");
      const std::size_t n = stack.size();
      int id = -1;
      if (n >= 2 && stack[n - 2] == "outInfo" && key == "typeIdentifier" && to_int(stack[n - 1], id) && id >= 0) {
        streams[id].type = std::string(value);
      } else if (n >= 3 && stack[n - 3] == "outInfo" && stack[n - 1] == "info" && to_int(stack[n - 2], id) && id >= 0 &&
                 (key == "sizeX" || key == "sizeY")) {
        int v = -1;
        if (!to_int(value, v)) return "bad " + std::string(key) + " \"" + std::string(value.substr(0, 20)) + "\"";
        (key == "sizeX" ? streams[id].size_x : streams[id].size_y) = v;
      }
    }
  }
  if (!stack.empty()) return "unclosed <node>";
  return std::nullopt;
}

class Aedat4Reader final : public FileReader {
 public:
  Aedat4Reader(const std::string& path, const ReaderOptions& options)
      : FileReader(path, options, Format::Aedat4, SensorSize{}) {
    char magic[kAedat4MagicBytes];
    if (!file_.read_exact(magic, sizeof magic) || std::memcmp(magic, kAedat4Magic, kAedat4MagicBytes) != 0) {
      validator_.fail(byte_at(0), "not an AEDAT 4.0 file (\"#!AER-DAT4.0\\r\\n\" expected)");
    }
    std::uint8_t len_bytes[4];
    if (!file_.read_exact(len_bytes, 4)) validator_.fail(byte_at(kAedat4MagicBytes), "truncated IO header size");
    const std::int64_t header_len = get_le_signed(len_bytes, 4);
    const std::uint64_t header_pos = kAedat4MagicBytes + 4;
    if (header_len < 8 || static_cast<std::uint64_t>(header_len) > kAedat4MaxHeaderBytes) {
      validator_.fail(byte_at(kAedat4MagicBytes), "bad IO header size " + std::to_string(header_len) + " (8.." +
                                                      std::to_string(kAedat4MaxHeaderBytes) + " bytes)");
    }
    if (static_cast<std::uint64_t>(header_len) > file_.size() - header_pos) {
      validator_.fail(byte_at(kAedat4MagicBytes), "truncated IO header (" + std::to_string(header_len) +
                                                      " bytes announced, " + std::to_string(file_.size() - header_pos) +
                                                      " left)");
    }
    std::vector<std::uint8_t> header(static_cast<std::size_t>(header_len));
    if (!file_.read_exact(header.data(), header.size())) validator_.fail(byte_at(header_pos), "truncated IO header");
    parse_io_header(header, header_pos, options);
    packets_end_ = data_table_ >= 0 ? static_cast<std::uint64_t>(data_table_) : file_.size();
    next_packet_ = file_.offset();
    if (packets_end_ < next_packet_ || packets_end_ > file_.size()) {
      validator_.fail(byte_at(header_pos), "data table position " + std::to_string(data_table_) +
                                               " outside the packets (file has " + std::to_string(file_.size()) +
                                               " bytes)");
    }
  }

  bool next_batch(EventBatch& out, std::size_t max_events) override {
    out.clear();
    while (out.size() < max_events) {
      // With events in hand, a live input whose next packet is not there yet ends the batch.
      if (elem_ == elem_count_ && !out.empty() && !file_.ready()) break;
      if (elem_ == elem_count_ && !load_packet()) break;
      const std::uint8_t* e = packet_.data() + elem_begin_ + 16 * elem_;
      const std::int64_t t = get_le_signed(e, 8);
      const std::int64_t x = get_le_signed(e + 8, 2);
      const std::int64_t y = get_le_signed(e + 10, 2);
      const auto p = static_cast<std::uint8_t>(e[12] != 0);
      const std::uint64_t index = elem_++;
      auto where = [&] {
        return byte_at(packet_offset_) + " (packet of stream " + std::to_string(event_stream_) + ", event " +
               std::to_string(index) + ")";
      };
      if (t < 0 || t > (Micros{1} << 62)) validator_.fail(where(), "timestamp " + std::to_string(t) + " us out of range");
      if (validator_.accept(t, x, y, where)) {
        out.push_back(Event{t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), p});
      }
    }
    return !out.empty();
  }

 private:
  void parse_io_header(const std::vector<std::uint8_t>& bytes, std::uint64_t at, const ReaderOptions& options) {
    const fb::Buffer b(bytes.data(), bytes.size());
    bool valid = true;
    const auto root = b.root();
    if (!root) validator_.fail(byte_at(at), "IO header: bad FlatBuffer root offset");
    const auto f_comp = b.field(*root, 0, 4, valid);
    const auto f_table = b.field(*root, 1, 8, valid);
    const auto f_info = b.field(*root, 2, 4, valid);
    if (!valid) validator_.fail(byte_at(at), "IO header: corrupt FlatBuffer table");
    const std::int64_t comp = f_comp ? static_cast<std::int32_t>(b.u(*f_comp, 4)) : 0;
    if (comp < 0 || comp > 4) validator_.fail(byte_at(at), "IO header: unknown compression type " + std::to_string(comp));
    compression_ = static_cast<Compression>(comp);
    data_table_ = f_table ? static_cast<std::int64_t>(b.u(*f_table, 8)) : -1;
    if (data_table_ < -1) validator_.fail(byte_at(at), "IO header: bad data table position " + std::to_string(data_table_));
    if (!f_info) validator_.fail(byte_at(at), "IO header: no info node (stream list)");
    const auto info = b.string(*f_info);
    if (!info) validator_.fail(byte_at(at), "IO header: corrupt info node string");
    if (auto err = parse_streams(*info, streams_)) validator_.fail(byte_at(at), "IO header info node: " + *err);
    for (const auto& [id, s] : streams_) {
      if (s.type == "EVTS") {
        event_stream_ = id;
        break;
      }
    }
    if (event_stream_ < 0) validator_.fail(byte_at(at), "no event stream (typeIdentifier EVTS) in the file");
    const StreamInfo& s = streams_[event_stream_];
    if (options.sensor) {
      validator_.set_sensor(*options.sensor);
    } else if (s.size_x >= 1 && s.size_y >= 1 && s.size_x <= 32767 && s.size_y <= 32767) {
      validator_.set_sensor(SensorSize{s.size_x, s.size_y});
    } else {
      validator_.fail(byte_at(at), "event stream " + std::to_string(event_stream_) +
                                       " has no valid sizeX / sizeY in the info node: pass --sensor WxH");
    }
  }

  // Reads packets until one of the event stream with at least one event.
  bool load_packet() {
    for (;;) {
      elem_ = elem_count_ = 0;
      if (next_packet_ == packets_end_) return false;
      const std::uint64_t at = next_packet_;
      if (packets_end_ - at < 8) {
        validator_.fail(byte_at(at), "truncated packet header (" + std::to_string(packets_end_ - at) + " bytes left)");
      }
      file_.seek(at);
      std::uint8_t h[8];
      const std::size_t got = file_.read(h, 8);
      // A stream (stdin) has no known end: its end between packets is the end of the events.
      if (got == 0 && file_.is_stream() && data_table_ < 0) return false;
      if (got != 8) validator_.fail(byte_at(at), "truncated packet header");
      const std::int64_t stream = get_le_signed(h, 4);
      const std::int64_t size = get_le_signed(h + 4, 4);
      if (size < 0 || static_cast<std::uint64_t>(size) > kAedat4MaxPacketBytes) {
        validator_.fail(byte_at(at), "bad packet size " + std::to_string(size) + " (0.." +
                                         std::to_string(kAedat4MaxPacketBytes) + " bytes)");
      }
      if (static_cast<std::uint64_t>(size) > packets_end_ - at - 8) {
        validator_.fail(byte_at(at), "truncated packet: " + std::to_string(size) + " bytes announced, " +
                                         std::to_string(packets_end_ - at - 8) + " left");
      }
      if (stream < 0 || streams_.find(static_cast<int>(stream)) == streams_.end()) {
        validator_.fail(byte_at(at), "packet for stream " + std::to_string(stream) + ", which the header does not list");
      }
      next_packet_ = at + 8 + static_cast<std::uint64_t>(size);
      if (stream != event_stream_) continue;  // frames, IMU, triggers: skipped unread
      packet_offset_ = at;
      raw_.resize(static_cast<std::size_t>(size));
      if (!file_.read_exact(raw_.data(), raw_.size())) validator_.fail(byte_at(at), "truncated packet");
      decode_packet(at);
      if (elem_count_ > 0) return true;
    }
  }

  void decode_packet(std::uint64_t at) {
    if (compression_ != Compression::None) {
      const Codec codec = compression_ == Compression::Lz4 || compression_ == Compression::Lz4High ? Codec::Lz4 : Codec::Zstd;
      if (auto err = decompressor_.decompress(codec, raw_.data(), raw_.size(), packet_, kAedat4MaxPacketBytes)) {
        validator_.fail(byte_at(at), "packet of stream " + std::to_string(event_stream_) + ": " + *err);
      }
    } else {
      packet_.swap(raw_);
    }
    const std::vector<std::uint8_t>* plain = &packet_;
    auto bad = [&](const std::string& what) {
      validator_.fail(byte_at(at), "event packet: " + what);
    };
    if (plain->size() < 4) bad("shorter than its size prefix");
    const std::uint64_t prefixed = get_le_signed(plain->data(), 4) & 0xFFFFFFFFu;
    if (prefixed > plain->size() - 4) bad("size prefix " + std::to_string(prefixed) + " larger than the packet");
    const fb::Buffer b(plain->data() + 4, static_cast<std::size_t>(prefixed));
    if (b.identifier() != "EVTS") bad("FlatBuffer identifier is not EVTS");
    bool valid = true;
    const auto root = b.root();
    if (!root) bad("bad FlatBuffer root offset");
    const auto f_elements = b.field(*root, 0, 4, valid);
    if (!valid) bad("corrupt FlatBuffer table");
    if (!f_elements) return;  // no events
    const auto span = b.vector(*f_elements, 16);
    if (!span) bad("event vector outside the packet");
    elem_begin_ = 4 + span->begin;
    elem_count_ = span->count;
  }

  Compression compression_ = Compression::None;
  std::int64_t data_table_ = -1;
  std::map<int, StreamInfo> streams_;
  int event_stream_ = -1;
  std::uint64_t packets_end_ = 0;
  std::uint64_t next_packet_ = 0;
  PacketDecompressor decompressor_;
  std::vector<std::uint8_t> raw_;
  std::vector<std::uint8_t> packet_;
  std::uint64_t packet_offset_ = 0;
  std::uint64_t elem_begin_ = 0;
  std::uint64_t elem_count_ = 0;
  std::uint64_t elem_ = 0;
};

}  // namespace

std::unique_ptr<EventReader> open_aedat4_reader(const std::string& path, const ReaderOptions& options) {
  return std::make_unique<Aedat4Reader>(path, options);
}

}  // namespace pltrack::io
