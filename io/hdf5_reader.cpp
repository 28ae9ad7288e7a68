// The HDF5 (DSEC layout) reader: the columns come from libhdf5 (in the
// helper process where there is one, io/hdf5_columns.hpp) a chunk at a
// time; this adds t_offset and applies every event check of the validator.
#include <functional>
#include <string>

#include "io/file_reader.hpp"
#include "io/hdf5_columns.hpp"
#include "io/hdf5_format.hpp"

namespace pltrack::io {
namespace {

class Hdf5Reader final : public FileReader {
 public:
  Hdf5Reader(const std::string& path, const ReaderOptions& options,
             const std::function<std::unique_ptr<Hdf5Columns>()>& open_columns)
      : FileReader(path, options, Format::Hdf5, kHdf5DefaultSensor) {
    try {
      columns_ = open_columns();
    } catch (const Hdf5Failure& f) {
      validator_.fail(f.where, f.what);
    }
    const Hdf5Header& h = columns_->header();
    validator_.set_sensor(options.sensor.value_or(h.stored.width > 0 ? h.stored : kHdf5DefaultSensor));
    t_offset_ = h.t_offset;
  }

  bool next_batch(EventBatch& out, std::size_t max_events) override {
    out.clear();
    while (out.size() < max_events) {
      if (pos_ == buf_[0].size() && !refill()) break;
      const std::uint64_t index = first_ + pos_;
      const std::int64_t t_rel = buf_[0][pos_], x = buf_[1][pos_], y = buf_[2][pos_], p = buf_[3][pos_];
      ++pos_;
      const auto where = [&] { return "event " + std::to_string(index); };
      Micros t = 0;
      if (__builtin_add_overflow(t_offset_, t_rel, &t)) {
        validator_.fail(where(), "t_offset + events/t overflows 64-bit microseconds");
      }
      if (p != 0 && p != 1) validator_.fail(where(), "polarity " + std::to_string(p) + " (events/p must be 0 or 1)");
      if (validator_.accept(t, x, y, where)) {
        out.push_back(Event{t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(p)});
      }
    }
    return !out.empty();
  }

 private:
  bool refill() {
    first_ += buf_[0].size();
    pos_ = 0;
    try {
      if (columns_->next_chunk(buf_)) return true;
    } catch (const Hdf5Failure& f) {
      validator_.fail(f.where, f.what);
    }
    for (auto& column : buf_) column.clear();
    return false;
  }

  std::unique_ptr<Hdf5Columns> columns_;
  Hdf5Chunk buf_;            // t, x, y, p, converted by libhdf5 from the stored types
  Micros t_offset_ = 0;
  std::uint64_t first_ = 0;  // index of buf_'s first event
  std::size_t pos_ = 0;      // the next event in buf_
};

}  // namespace

std::unique_ptr<EventReader> open_hdf5_reader(const std::string& path, const ReaderOptions& options) {
  return std::make_unique<Hdf5Reader>(path, options, [&] { return open_hdf5_columns(path); });
}

std::unique_ptr<EventReader> open_hdf5_pipe_reader(const std::string& records, const ReaderOptions& options) {
  return std::make_unique<Hdf5Reader>(records, options, [&] { return open_hdf5_pipe_columns(records); });
}

}  // namespace pltrack::io
