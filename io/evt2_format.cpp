#include "io/evt2_format.hpp"

#include <cstdio>

#include "io/file_reader.hpp"
#include "io/prophesee_header.hpp"
#include "io/raw_words.hpp"

namespace pltrack::io {
namespace {

constexpr Micros kMaxEpoch = Micros{1} << 62;

class Evt2Reader final : public FileReader {
 public:
  Evt2Reader(const std::string& path, const ReaderOptions& options)
      : FileReader(path, options, Format::Evt2, SensorSize{}), markers_(options.time_markers) {
    const PropheseeHeader h = read_prophesee_header(file_);
    if (h.format != Format::Evt2) validator_.fail(byte_at(0), "not an EVT 2.0 file (header says " + h.encoding + ")");
    validator_.set_sensor(prophesee_sensor_size(h, options, path));
    words_.emplace(file_);
  }

  bool next_batch(EventBatch& out, std::size_t max_events) override {
    out.clear();
    std::uint32_t w = 0;
    std::uint64_t offset = 0;
    // With events (or a time) in hand, a live input that has nothing more now ends the batch.
    while (out.size() < max_events && ((out.empty() && out.time_floor == kNever) || words_->ready()) &&
           words_->next(w, offset)) {
      const unsigned type = w >> 28;
      switch (type) {
        case 0x0:
        case 0x1: {
          auto where = [&] { return byte_at(offset); };
          if (!have_time_) {
            validator_.incomplete(1, where, "CD event before the first EVT_TIME_HIGH word");
            break;
          }
          const Micros t = time_base_ + static_cast<Micros>((w >> 22) & 0x3F);
          const std::int64_t x = (w >> 11) & 0x7FF;
          const std::int64_t y = w & 0x7FF;
          if (validator_.accept(t, x, y, where)) {
            out.push_back(Event{t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                                static_cast<std::uint8_t>(type)});
          }
          break;
        }
        case 0x8: {
          const std::uint64_t high = w & 0x0FFFFFFF;
          if (have_time_ && high < last_high_ && last_high_ - high >= (std::uint64_t{1} << 27)) {
            // 34-bit time wrapped around
            if (epoch_ > kMaxEpoch) validator_.fail(byte_at(offset), "too many time wrap-arounds (time beyond 2^62 us)");
            epoch_ += Micros{1} << 34;
          }
          last_high_ = high;
          have_time_ = true;
          time_base_ = epoch_ + static_cast<Micros>(high << 6);
          // The period's events are at time_base_ + 0..63 us.
          if (markers_ && time_base_ > floor_) {
            floor_ = time_base_;
            validator_.passed_time(floor_);
            out.time_floor = floor_;
          }
          break;
        }
        case 0xA:  // EXT_TRIGGER
        case 0xE:  // OTHERS
        case 0xF:  // CONTINUED
          break;
        default: {
          char buf[16];
          std::snprintf(buf, sizeof buf, "0x%X", type);
          validator_.fail(byte_at(offset), std::string("reserved EVT 2.0 word type ") + buf + " (garbage or not EVT 2.0)");
        }
      }
    }
    return !out.empty() || out.time_floor != kNever;
  }

 private:
  std::optional<RawWordStream<std::uint32_t>> words_;
  const bool markers_;
  Micros floor_ = kNever;
  bool have_time_ = false;
  std::uint64_t last_high_ = 0;
  Micros epoch_ = 0;
  Micros time_base_ = 0;
};

}  // namespace

std::unique_ptr<EventReader> open_evt2_reader(const std::string& path, const ReaderOptions& options) {
  return std::make_unique<Evt2Reader>(path, options);
}

}  // namespace pltrack::io
