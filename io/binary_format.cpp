#include "io/binary_format.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "io/file_reader.hpp"

namespace pltrack::io {
namespace {

void put_le(unsigned char* p, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
std::uint64_t get_le(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  return v;
}

constexpr std::size_t kChunkEvents = 1 << 16;

class BinaryReader final : public FileReader {
 public:
  BinaryReader(const std::string& path, const ReaderOptions& options)
      : FileReader(path, options, Format::Binary, SensorSize{}) {
    unsigned char h[kBinaryHeaderBytes];
    if (!file_.read_exact(h, sizeof h)) {
      validator_.fail(byte_at(file_.offset()), "truncated header (24 bytes expected)");
    }
    if (std::memcmp(h, kBinaryMagic, 8) != 0) validator_.fail(byte_at(0), "not a pltrack binary event file (bad magic)");
    SensorSize s{static_cast<int>(get_le(h + 8, 2)), static_cast<int>(get_le(h + 10, 2))};
    if (s.width < 1 || s.width > kBinaryMaxWidth || s.height < 1 || s.height > kBinaryMaxHeight) {
      validator_.fail(byte_at(8), "bad sensor size " + std::to_string(s.width) + "x" + std::to_string(s.height));
    }
    if (get_le(h + 12, 4) != 0) validator_.fail(byte_at(12), "unknown flags");
    t_base_ = static_cast<Micros>(get_le(h + 16, 8));
    if (t_base_ < -(Micros{1} << 60) || t_base_ > (Micros{1} << 60)) validator_.fail(byte_at(16), "t_base out of range");
    validator_.set_sensor(options.sensor.value_or(s));
    const std::uint64_t body = file_.size() - kBinaryHeaderBytes;
    // A stream's size is unknown: a partial last record shows up in refill().
    if (!file_.is_stream() && (file_.size() < kBinaryHeaderBytes || body % 8 != 0)) {
      validator_.fail(byte_at(kBinaryHeaderBytes + body / 8 * 8),
                      "truncated event record (file size is not 24 + 8 n bytes)");
    }
    buf_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(body, kChunkEvents * 8)));
  }

  bool next_batch(EventBatch& out, std::size_t max_events) override {
    // The batch's arrays are overwritten from the start and cut to size at
    // the end, so a batch reused with chunks of one size is never zeroed.
    std::size_t filled = 0;
    while (filled < max_events) {
      // With events in hand, a live input that has nothing more now ends the batch.
      if (len_ - pos_ < 8 && filled > 0 && !file_.ready()) break;
      if (len_ - pos_ < 8 && !refill()) break;
      filled = decode(out, filled, std::min((len_ - pos_) / 8, max_events - filled));
    }
    out.t.resize(filled);
    out.x.resize(filled);
    out.y.resize(filled);
    out.p.resize(filled);
    return filled > 0;
  }

 private:
  // Decodes the next n records of the buffer into the batch's arrays from
  // index base on; returns base + the number kept. The
  // usual event (inside the sensor, not back in time) is checked and stored
  // here, with the validator's state in locals (EventValidator::passed);
  // any other goes through validator_.accept(), which fails or drops it.
  // Per event this saved a push_back on each of four arrays and the
  // reloads that each byte store forced (a third of the reader's time).
  std::size_t decode(EventBatch& out, std::size_t base, std::size_t n) {
    const auto grow = [&](auto& v) {
      if (v.size() < base + n) v.resize(base + n);
    };
    grow(out.t);
    grow(out.x);
    grow(out.y);
    grow(out.p);
    Micros* ts = out.t.data() + base;
    std::uint16_t* xs = out.x.data() + base;
    std::uint16_t* ys = out.y.data() + base;
    std::uint8_t* ps = out.p.data() + base;
    const std::int64_t width = validator_.sensor().width, height = validator_.sensor().height;
    const Micros t_base = t_base_;
    Micros last = validator_.last_t();
    std::size_t kept = 0;
    const unsigned char* r = buf_.data() + pos_;
    for (std::size_t k = 0; k < n; ++k, r += 8) {
      const std::uint64_t w = get_le(r, 8);
      const Micros t = t_base + static_cast<Micros>(w & kBinaryMaxDt);
      const std::int64_t x = static_cast<std::int64_t>((w >> 40) & 0xFFF);
      const std::int64_t y = static_cast<std::int64_t>((w >> 52) & 0x7FF);
      if (!(x < width && y < height && t >= last)) {
        validator_.passed(last);
        const std::uint64_t record_offset = file_.offset() - (len_ - pos_) + 8 * k;
        if (!validator_.accept(t, x, y, [&] { return byte_at(record_offset); })) continue;
      }
      last = t;
      ts[kept] = t;
      xs[kept] = static_cast<std::uint16_t>(x);
      ys[kept] = static_cast<std::uint16_t>(y);
      ps[kept] = static_cast<std::uint8_t>(w >> 63);
      ++kept;
    }
    validator_.passed(last);
    pos_ += 8 * n;
    return base + kept;
  }

  // Reads what is there (on a pipe, a record may arrive in two pieces:
  // the part read keeps its place at the buffer's start).
  bool refill() {
    const std::size_t rest = len_ - pos_;
    if (rest > 0) std::memmove(buf_.data(), buf_.data() + pos_, rest);  // (an empty body has no buffer at all)
    pos_ = 0;
    len_ = rest;
    while (len_ < 8) {
      const std::size_t got = file_.read_some(buf_.data() + len_, buf_.size() - len_);
      if (got == 0) break;
      len_ += got;
    }
    if (len_ % 8 != 0 && len_ < 8) validator_.fail(byte_at(file_.offset() - len_), "truncated event record");
    return len_ >= 8;
  }

  Micros t_base_ = 0;
  std::vector<unsigned char> buf_;
  std::size_t pos_ = 0;
  std::size_t len_ = 0;
};

class BinaryWriter final : public EventWriter {
 public:
  BinaryWriter(const std::string& path, SensorSize sensor) : file_(path), sensor_(sensor) {
    if (sensor.width < 1 || sensor.width > kBinaryMaxWidth || sensor.height < 1 || sensor.height > kBinaryMaxHeight) {
      throw std::runtime_error(path + ": sensor " + std::to_string(sensor.width) + "x" + std::to_string(sensor.height) +
                               " does not fit the binary format (at most 4096x2048)");
    }
  }
  void write(const EventBatch& b) override {
    if (b.empty()) return;
    if (!header_written_) write_header(b.t[0]);
    buf_.resize(b.size() * 8);
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (b.t[i] < last_t_ || b.t[i] - t_base_ > static_cast<Micros>(kBinaryMaxDt) || b.x[i] >= sensor_.width ||
          b.y[i] >= sensor_.height) {
        throw std::runtime_error(file_.path() + ": event " + std::to_string(written_ + i) +
                                 " cannot be stored (outside the sensor, backwards in time, or more than 12 days after the first)");
      }
      last_t_ = b.t[i];
      const std::uint64_t w = static_cast<std::uint64_t>(b.t[i] - t_base_) | (std::uint64_t{b.x[i]} << 40) |
                              (std::uint64_t{b.y[i]} << 52) | (std::uint64_t{b.p[i] ? 1u : 0u} << 63);
      put_le(buf_.data() + 8 * i, w, 8);
    }
    file_.write(buf_.data(), buf_.size());
    written_ += b.size();
  }
  void flush() override { file_.flush(); }
  void finish() override {
    if (!header_written_) write_header(0);
    file_.commit();
  }

 private:
  void write_header(Micros t_base) {
    unsigned char h[kBinaryHeaderBytes] = {};
    std::memcpy(h, kBinaryMagic, 8);
    put_le(h + 8, static_cast<std::uint64_t>(sensor_.width), 2);
    put_le(h + 10, static_cast<std::uint64_t>(sensor_.height), 2);
    put_le(h + 16, static_cast<std::uint64_t>(t_base), 8);
    file_.write(h, sizeof h);
    t_base_ = t_base;
    last_t_ = t_base;
    header_written_ = true;
  }

  AtomicOutputFile file_;
  SensorSize sensor_;
  bool header_written_ = false;
  Micros t_base_ = 0;
  Micros last_t_ = 0;
  std::uint64_t written_ = 0;
  std::vector<unsigned char> buf_;
};

}  // namespace

std::unique_ptr<EventReader> open_binary_reader(const std::string& path, const ReaderOptions& options) {
  return std::make_unique<BinaryReader>(path, options);
}

std::unique_ptr<EventWriter> open_binary_writer(const std::string& path, SensorSize sensor) {
  return std::make_unique<BinaryWriter>(path, sensor);
}

}  // namespace pltrack::io
