#include "io/rosbag_format.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <string_view>
#include <vector>

#include "io/decompress.hpp"
#include "io/file_reader.hpp"
#include "io/ros_event_messages.hpp"
#include "io/rosbag_records.hpp"

namespace pltrack::io {
namespace {

using namespace rosbag;  // the record layer (io/rosbag_records.hpp)

struct Connection {
  BagTopic info;
  Kind kind = Kind::None;
  std::string where;  // its record's position, for a late error about it
};

// A record's header, read; its data not yet.
struct Record {
  std::uint64_t at = 0;
  std::uint8_t op = 0;
  std::uint64_t data_at = 0;
  std::uint64_t data_len = 0;
};

class RosbagReader final : public FileReader {
 public:
  RosbagReader(const std::string& path, const ReaderOptions& options)
      : FileReader(path, options, Format::Rosbag, SensorSize{}),
        options_(options),
        messages_(validator_, [this](std::uint64_t off) { return where(off); }, options.sensor) {
    char magic[kRosbagMagicBytes];
    if (!file_.read_exact(magic, sizeof magic) || std::memcmp(magic, kRosbagMagic, kRosbagMagicBytes) != 0) {
      validator_.fail(byte_at(0), "not a ROS bag 2.0 file (\"#ROSBAG V2.0\" expected)");
    }
    Record r;
    if (!read_record(r) || r.op != kBagHeader) validator_.fail(byte_at(kRosbagMagicBytes), "no bag header record");
    const std::uint64_t index_pos = file_int_field("index_pos", 8, r.at);
    skip_data(r);
    const std::uint64_t first = file_.offset();
    // The index (connections) lets the first event topic be chosen by ID;
    // a pipe cannot go there and back, nor can an unfinished bag (index_pos 0).
    if (!file_.is_stream() && index_pos != 0) {
      if (index_pos < first || index_pos > file_.size()) {
        validator_.fail(byte_at(r.at), "index_pos " + std::to_string(index_pos) + " outside the file");
      }
      defer_selection_ = true;
      file_.seek(index_pos);
      while (read_record(r)) {
        if (r.op == kConnection) {
          load_record(r);
          chunk_record();
        } else {
          skip_data(r);
        }
      }
      defer_selection_ = false;
      for (auto& [id, c] : conns_) select_if_wanted(c);
      if (selected_.empty() && !conns_.empty()) validator_.fail(byte_at(index_pos), not_found());
      file_.seek(first);
    }
    if (next_message()) return;  // the sensor size is known now
    if (selected_.empty()) validator_.fail(byte_at(file_.offset()), not_found());
    if (!options.sensor) {
      validator_.fail(byte_at(file_.offset()),
                      "topic " + selected_ + " has no messages: sensor size unknown (pass --sensor WxH)");
    }
    validator_.set_sensor(*options.sensor);
  }

  bool next_batch(EventBatch& out, std::size_t max_events) override {
    out.clear();
    while (out.size() < max_events) {
      if (messages_.pending()) {
        messages_.drain(out, max_events);
        continue;
      }
      // With events in hand, a live input whose next record is not there yet ends the batch.
      if (messages_.done() && !out.empty() && chunk_pos_ >= chunk_len_ && !file_.ready()) break;
      if (messages_.done() && !next_message()) break;
      messages_.drain(out, max_events);
    }
    return !out.empty();
  }

  std::vector<BagTopic> topics() const {
    std::vector<BagTopic> out;
    for (const auto& [id, c] : conns_) out.push_back(c.info);
    return out;
  }

 private:
  // ---- records of the file ----

  // Reads a record's header at the file's position; false at the end of the file.
  bool read_record(Record& r) {
    r.at = file_.offset();
    std::uint8_t len[4];
    const std::size_t got = file_.read(len, 4);
    if (got == 0) return false;
    if (got != 4) validator_.fail(byte_at(r.at), "truncated record (header length cut off)");
    const std::uint64_t header_len = le(len, 4);
    if (header_len > kMaxHeaderBytes || header_len > file_.size() - file_.offset()) {
      validator_.fail(byte_at(r.at), "bad record header length " + std::to_string(header_len) +
                                         (header_len > kMaxHeaderBytes ? " (garbage?)" : " (truncated file?)"));
    }
    header_.resize(static_cast<std::size_t>(header_len));
    std::uint8_t data_len[4];
    if (!file_.read_exact(header_.data(), header_.size()) || !file_.read_exact(data_len, 4)) {
      validator_.fail(byte_at(r.at), "truncated record header");
    }
    if (auto err = parse_fields(header_.data(), header_.size(), fields_)) validator_.fail(byte_at(r.at + 4), *err);
    r.op = op_of(r.at);
    r.data_at = file_.offset();
    r.data_len = le(data_len, 4);
    if (r.data_len > kMaxDataBytes) {
      validator_.fail(byte_at(r.at), "record data of " + std::to_string(r.data_len) + " bytes (more than " +
                                         std::to_string(kMaxDataBytes) + ": garbage?)");
    }
    if (r.data_len > file_.size() - r.data_at) {
      validator_.fail(byte_at(r.at), "truncated record: " + std::to_string(r.data_len) + " data bytes announced, " +
                                         std::to_string(file_.size() - r.data_at) + " left");
    }
    return true;
  }

  // Reads the record's data; on a pipe in steps, so that garbage announcing
  // a huge record fails at the end of the input instead of allocating it.
  void read_data(const Record& r, std::vector<std::uint8_t>& out) {
    out.clear();
    while (out.size() < r.data_len) {
      const std::size_t old = out.size();
      out.resize(static_cast<std::size_t>(std::min<std::uint64_t>(r.data_len, old + (std::size_t{1} << 20))));
      if (!file_.read_exact(out.data() + old, out.size() - old)) validator_.fail(byte_at(r.at), "truncated record data");
    }
  }

  void skip_data(const Record& r) { file_.seek(r.data_at + r.data_len); }

  std::uint8_t op_of(std::uint64_t at) {
    const Field* f = find_field(fields_, "op");
    if (!f || f->value.size() != 1) validator_.fail(byte_at(at), "record without a one-byte op field");
    return static_cast<std::uint8_t>(f->value[0]);
  }

  // An integer header field of the record read last; `at`: its byte in the file.
  std::uint64_t file_int_field(std::string_view name, std::size_t bytes, std::uint64_t at) {
    const Field* f = find_field(fields_, name);
    if (!f || f->value.size() != bytes) {
      validator_.fail(byte_at(at), "record without a " + std::to_string(bytes * 8) + "-bit " + std::string(name) + " field");
    }
    return le(reinterpret_cast<const std::uint8_t*>(f->value.data()), static_cast<int>(bytes));
  }

  // The same for a record in the buffer; `at`: its offset there.
  std::uint32_t u32_field(std::string_view name, std::uint64_t at) {
    const Field* f = find_field(fields_, name);
    if (!f || f->value.size() != 4) fail_at(at, "record without a 32-bit " + std::string(name) + " field");
    return static_cast<std::uint32_t>(le(reinterpret_cast<const std::uint8_t*>(f->value.data()), 4));
  }

  // A connection or message record outside any chunk: the whole record
  // becomes the buffer, parsed like a chunk holding just it.
  void load_record(const Record& r) {
    read_data(r, raw_);
    data_.resize(8 + header_.size() + raw_.size());
    const std::uint64_t lens[2] = {header_.size(), raw_.size()};
    for (int i = 0; i < 4; ++i) {
      data_[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(lens[0] >> (8 * i));
      data_[4 + header_.size() + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(lens[1] >> (8 * i));
    }
    std::copy(header_.begin(), header_.end(), data_.begin() + 4);
    std::copy(raw_.begin(), raw_.end(), data_.begin() + 8 + static_cast<std::ptrdiff_t>(header_.size()));
    buffer(data_, r.at);
    chunk_pos_ = 0;
    chunk_len_ = data_.size();
  }

  // ---- the buffer being read: a chunk's (decompressed) data or a record's data ----

  void buffer(const std::vector<std::uint8_t>& b, std::uint64_t file_at, const char* codec = nullptr) {
    buf_ = b.data();
    buf_len_ = b.size();
    buf_at_ = file_at;
    codec_ = codec;
  }

  // An error position for an offset into the buffer (or, for offsets of
  // the file, with fail_at()).
  std::string where(std::uint64_t off) const {
    if (!codec_) return byte_at(buf_at_ + off);
    return byte_at(chunk_at_) + " (" + codec_ + " chunk), byte " + std::to_string(off) + " of its decompressed data";
  }
  [[noreturn]] void fail_at(std::uint64_t buffer_off, const std::string& what) const {
    validator_.fail(where(buffer_off), what);
  }

  // Finds the next message of the selected topic and starts it; false at the end.
  bool next_message() {
    for (;;) {
      if (chunk_pos_ < chunk_len_) {
        if (chunk_record()) return true;
        continue;
      }
      chunk_pos_ = chunk_len_ = 0;
      Record r;
      if (!read_record(r)) return false;
      switch (r.op) {
        case kChunk:
          load_chunk(r);
          break;
        case kConnection:  // outside chunks: rosbag writes them inside, the format allows both
        case kMessage:
          load_record(r);
          break;
        case kIndex:
        case kChunkInfo:
          skip_data(r);
          break;
        case kBagHeader:
          validator_.fail(byte_at(r.at), "a second bag header record");
        default:
          validator_.fail(byte_at(r.at), "unknown record op " + std::to_string(r.op));
      }
    }
  }

  void load_chunk(const Record& r) {
    const Field* comp = find_field(fields_, "compression");
    if (!comp) validator_.fail(byte_at(r.at), "chunk without a compression field");
    const std::uint64_t size = file_int_field("size", 4, r.at);
    if (size > kMaxDataBytes) validator_.fail(byte_at(r.at), "chunk size " + std::to_string(size) + " too large (garbage?)");
    const std::string compression(comp->value);
    read_data(r, raw_);
    chunk_at_ = r.at;
    if (compression == "none") {
      if (size != raw_.size()) {
        validator_.fail(byte_at(r.at), "uncompressed chunk of " + std::to_string(raw_.size()) +
                                           " bytes with size field " + std::to_string(size));
      }
      chunk_.swap(raw_);
      buffer(chunk_, r.data_at);
    } else if (compression == "lz4" || compression == "bz2") {
      std::optional<std::string> err =
          compression == "lz4"
              ? lz4_.decompress(Codec::Lz4, raw_.data(), raw_.size(), chunk_, static_cast<std::size_t>(size))
              : bz2_decompress(raw_.data(), raw_.size(), chunk_, static_cast<std::size_t>(size));
      if (!err && chunk_.size() != size) err = "decompressed to " + std::to_string(chunk_.size()) + " bytes, size field says " + std::to_string(size);
      if (err) validator_.fail(byte_at(r.at), compression + " chunk: " + *err);
      buffer(chunk_, r.data_at, compression == "lz4" ? "lz4" : "bz2");
    } else {
      validator_.fail(byte_at(r.at), "chunk compression \"" + compression.substr(0, 20) + "\" (none, bz2 or lz4 expected)");
    }
    chunk_pos_ = 0;
    chunk_len_ = chunk_.size();
  }

  // One record inside the chunk at chunk_pos_; true if it started a message.
  bool chunk_record() {
    const std::uint64_t at = chunk_pos_;
    const std::size_t left = chunk_len_ - chunk_pos_;
    if (left < 4) fail_at(at, "truncated record inside the chunk");
    const std::uint64_t header_len = le(buf_ + at, 4);
    if (header_len > left - 4 || left - 4 - header_len < 4) fail_at(at, "record header overruns the chunk");
    if (auto err = parse_fields(buf_ + at + 4, static_cast<std::size_t>(header_len), fields_)) fail_at(at + 4, *err);
    const std::uint64_t data_at = at + 8 + header_len;
    const std::uint64_t data_len = le(buf_ + at + 4 + header_len, 4);
    if (data_len > chunk_len_ - data_at) fail_at(at, "record data overruns the chunk");
    chunk_pos_ = static_cast<std::size_t>(data_at + data_len);
    const Field* op = find_field(fields_, "op");
    if (!op || op->value.size() != 1) fail_at(at, "record without a one-byte op field");
    if (op->value[0] == kConnection) {
      add_connection(static_cast<std::size_t>(data_at), static_cast<std::size_t>(data_len), at);
      return false;
    }
    if (op->value[0] == kMessage) return message(static_cast<std::size_t>(data_at), static_cast<std::size_t>(data_len));
    fail_at(at, "record op " + std::to_string(static_cast<unsigned>(static_cast<std::uint8_t>(op->value[0]))) +
                    " inside a chunk (only connections and messages belong there)");
  }

  // ---- connections and topic selection ----

  // A connection record: header fields in fields_, data [off, off + n) of the buffer.
  void add_connection(std::size_t off, std::size_t n, std::uint64_t at) {
    const std::uint32_t id = u32_field("conn", at);
    const Field* topic = find_field(fields_, "topic");
    if (!topic) fail_at(at, "connection record without a topic field");
    std::vector<Field> data;
    if (auto err = parse_fields(buf_ + off, n, data)) fail_at(off, "connection data: " + *err);
    const Field* type = find_field(data, "type");
    if (!type) fail_at(off, "connection data without a type field");
    auto [it, fresh] = conns_.try_emplace(id);
    if (!fresh) return;  // the same connection again (chunk, then index)
    Connection& c = it->second;
    c.info.topic = std::string(topic->value);
    c.info.type = std::string(type->value);
    c.kind = kind_of(type->value);
    c.info.events = c.kind != Kind::None;
    c.where = where(at);
    if (!defer_selection_) select_if_wanted(c);
  }

  void select_if_wanted(Connection& c) {
    if (selected_.empty()) {
      const bool wanted = options_.topic.empty() ? c.info.events : c.info.topic == options_.topic;
      if (!wanted) return;
      if (!c.info.events) {
        validator_.fail(c.where, "topic " + c.info.topic + " has type " + c.info.type +
                        ", not an event message (dvs_msgs/EventArray, prophesee_event_msgs/EventArray, "
                        "event_camera_msgs/EventPacket)");
      }
      selected_ = c.info.topic;
    }
    c.info.selected = c.info.topic == selected_;
  }

  std::string not_found() const {
    return (options_.topic.empty() ? std::string("no event topic (dvs_msgs/EventArray, prophesee_event_msgs/EventArray, "
                                                 "event_camera_msgs/EventPacket) in the bag")
                                   : "no topic " + options_.topic + " in the bag") +
           topic_list();
  }

  std::string topic_list() const {
    std::string out;
    for (const auto& [id, c] : conns_) {
      out += out.empty() ? "; topics: " : ", ";
      out += c.info.topic + " (" + c.info.type + ")";
    }
    return out.empty() ? "; no topics" : out;
  }

  // ---- messages ----

  // A message record: header fields in fields_, data [off, off + n) of the
  // buffer. Starts it if it belongs to the selected topic.
  bool message(std::size_t off, std::size_t n) {
    const std::uint32_t id = u32_field("conn", off);
    auto it = conns_.find(id);
    if (it == conns_.end()) fail_at(off, "message on connection " + std::to_string(id) + " before its connection record");
    Connection& c = it->second;
    ++c.info.messages;
    if (!c.info.selected) return false;
    messages_.start(c.kind, c.info.type, selected_, buf_, off, n);
    return true;
  }

  ReaderOptions options_;
  std::vector<std::uint8_t> header_;
  std::vector<Field> fields_;
  std::vector<std::uint8_t> data_;   // a record's data outside chunks
  std::vector<std::uint8_t> raw_;    // a chunk as stored
  std::vector<std::uint8_t> chunk_;  // a chunk's records
  PacketDecompressor lz4_;
  const std::uint8_t* buf_ = nullptr;
  std::size_t buf_len_ = 0;
  std::uint64_t buf_at_ = 0;
  const char* codec_ = nullptr;  // null: buffer offsets map to file bytes
  std::uint64_t chunk_at_ = 0;
  std::size_t chunk_pos_ = 0;
  std::size_t chunk_len_ = 0;
  std::map<std::uint32_t, Connection> conns_;
  bool defer_selection_ = false;
  std::string selected_;
  RosEventMessages messages_;  // the selected topic's messages, decoded
};

}  // namespace

std::unique_ptr<EventReader> open_rosbag_reader(const std::string& path, const ReaderOptions& options) {
  return std::make_unique<RosbagReader>(path, options);
}

std::optional<std::vector<BagTopic>> bag_topics(const EventReader& reader) {
  if (const auto* bag = dynamic_cast<const RosbagReader*>(&reader)) return bag->topics();
  return std::nullopt;
}

}  // namespace pltrack::io
