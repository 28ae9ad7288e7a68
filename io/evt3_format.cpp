#include "io/evt3_format.hpp"

#include "io/evt3_decoder.hpp"
#include "io/file_reader.hpp"
#include "io/prophesee_header.hpp"
#include "io/raw_words.hpp"

namespace pltrack::io {
namespace {

class Evt3Reader final : public FileReader {
 public:
  Evt3Reader(const std::string& path, const ReaderOptions& options)
      : FileReader(path, options, Format::Evt3, SensorSize{}), decoder_(validator_, byte_at, options.time_markers) {
    const PropheseeHeader h = read_prophesee_header(file_);
    if (h.format != Format::Evt3) validator_.fail(byte_at(0), "not an EVT 3.0 file (header says " + h.encoding + ")");
    validator_.set_sensor(prophesee_sensor_size(h, options, path));
    words_.emplace(file_);
  }

  bool next_batch(EventBatch& out, std::size_t max_events) override {
    out.clear();
    if (decoder_.pending()) decoder_.drain(out, max_events);
    std::uint16_t w = 0;
    std::uint64_t offset = 0;
    // With events (or a time) in hand, a live input that has nothing more now ends the batch.
    while (out.size() < max_events && ((out.empty() && out.time_floor == kNever) || words_->ready()) &&
           words_->next(w, offset)) {
      decoder_.word(w, offset, out, max_events);
    }
    return !out.empty() || out.time_floor != kNever;
  }

 private:
  Evt3Decoder decoder_;
  std::optional<RawWordStream<std::uint16_t>> words_;
};

}  // namespace

std::unique_ptr<EventReader> open_evt3_reader(const std::string& path, const ReaderOptions& options) {
  return std::make_unique<Evt3Reader>(path, options);
}

}  // namespace pltrack::io
