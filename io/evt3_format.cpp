#include "io/evt3_format.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>

#include "io/file_reader.hpp"
#include "io/prophesee_header.hpp"
#include "io/raw_words.hpp"

namespace pltrack::io {
namespace {

constexpr Micros kMaxEpoch = Micros{1} << 62;

class Evt3Reader final : public FileReader {
 public:
  Evt3Reader(const std::string& path, const ReaderOptions& options)
      : FileReader(path, options, Format::Evt3, SensorSize{}) {
    const PropheseeHeader h = read_prophesee_header(file_);
    if (h.format != Format::Evt3) validator_.fail(byte_at(0), "not an EVT 3.0 file (header says " + h.encoding + ")");
    validator_.set_sensor(prophesee_sensor_size(h, options, path));
    words_.emplace(file_);
  }

  bool next_batch(EventBatch& out, std::size_t max_events) override {
    out.clear();
    if (pending_mask_ != 0) drain_vector(out, max_events);
    std::uint16_t w = 0;
    std::uint64_t offset = 0;
    while (out.size() < max_events && words_->next(w, offset)) {
      const unsigned type = w >> 12;
      switch (type) {
        case 0x0:  // EVT_ADDR_Y
          y_ = w & 0x7FF;
          have_y_ = true;
          break;
        case 0x2: {  // EVT_ADDR_X: one event
          auto where = [&] { return byte_at(offset); };
          if (!ready(1, offset)) break;
          const std::int64_t x = w & 0x7FF;
          if (validator_.accept(t(), x, y_, where)) {
            out.push_back(Event{t(), static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y_),
                                static_cast<std::uint8_t>((w >> 11) & 1)});
          }
          break;
        }
        case 0x3:  // VECT_BASE_X
          base_x_ = w & 0x7FF;
          base_p_ = static_cast<std::uint8_t>((w >> 11) & 1);
          have_base_ = true;
          break;
        case 0x4:  // VECT_12
        case 0x5: {  // VECT_8
          const unsigned width = type == 0x4 ? 12 : 8;
          const unsigned mask = w & ((1u << width) - 1);
          if (!have_base_) {
            validator_.incomplete(static_cast<std::uint64_t>(std::popcount(mask)), [&] { return byte_at(offset); },
                                  "vector event (VECT_12 / VECT_8) without a VECT_BASE_X before it");
            break;
          }
          if (ready(static_cast<std::uint64_t>(std::popcount(mask)), offset)) {
            pending_mask_ = mask;
            pending_x_ = base_x_;
            pending_offset_ = offset;
            drain_vector(out, max_events);
          }
          base_x_ = std::min<std::uint32_t>(base_x_ + width, 1u << 16);  // stays outside any sensor
          break;
        }
        case 0x6:  // EVT_TIME_LOW
          low_ = w & 0xFFF;
          break;
        case 0x8: {  // EVT_TIME_HIGH
          const std::uint32_t high = w & 0xFFF;
          if (have_time_ && high < high_ && high_ - high >= 2048) {
            // 24-bit time wrapped around
            if (epoch_ > kMaxEpoch) validator_.fail(byte_at(offset), "too many time wrap-arounds (time beyond 2^62 us)");
            epoch_ += Micros{1} << 24;
          }
          high_ = high;
          have_time_ = true;
          break;
        }
        case 0x7:  // CONTINUED_4
        case 0xA:  // EXT_TRIGGER
        case 0xE:  // OTHERS
        case 0xF:  // CONTINUED_12
          break;
        default: {
          char buf[16];
          std::snprintf(buf, sizeof buf, "0x%X", type);
          validator_.fail(byte_at(offset), std::string("reserved EVT 3.0 word type ") + buf + " (garbage or not EVT 3.0)");
        }
      }
    }
    return !out.empty();
  }

 private:
  Micros t() const { return epoch_ + static_cast<Micros>((std::uint64_t{high_} << 12) | low_); }

  // Time and row known? Otherwise the n events are an error (or dropped).
  bool ready(std::uint64_t n, std::uint64_t offset) {
    if (have_time_ && have_y_) return true;
    validator_.incomplete(n, [&] { return byte_at(offset); },
                          have_time_ ? "CD event before the first EVT_ADDR_Y word (no row)"
                                     : "CD event before the first EVT_TIME_HIGH word (no time base)");
    return false;
  }

  // Emits the set bits of the pending vector, lowest first, while there is room.
  void drain_vector(EventBatch& out, std::size_t max_events) {
    while (pending_mask_ != 0 && out.size() < max_events) {
      const int i = std::countr_zero(pending_mask_);
      pending_mask_ &= pending_mask_ - 1;
      const std::int64_t x = static_cast<std::int64_t>(pending_x_) + i;
      if (validator_.accept(t(), x, y_, [&] { return byte_at(pending_offset_); })) {
        out.push_back(Event{t(), static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y_), base_p_});
      }
    }
  }

  std::optional<RawWordStream<std::uint16_t>> words_;
  bool have_time_ = false;
  bool have_y_ = false;
  bool have_base_ = false;
  std::uint32_t high_ = 0;
  std::uint32_t low_ = 0;
  Micros epoch_ = 0;
  std::int64_t y_ = 0;
  std::uint32_t base_x_ = 0;
  std::uint8_t base_p_ = 0;
  unsigned pending_mask_ = 0;
  std::uint32_t pending_x_ = 0;
  std::uint64_t pending_offset_ = 0;
};

}  // namespace

std::unique_ptr<EventReader> open_evt3_reader(const std::string& path, const ReaderOptions& options) {
  return std::make_unique<Evt3Reader>(path, options);
}

}  // namespace pltrack::io
