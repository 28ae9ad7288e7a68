// The HDF5 (DSEC layout) reader: four parallel 1-D datasets read in
// hyperslabs of kChunkEvents, so memory stays bounded on any file.
#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "io/file_reader.hpp"
#include "io/hdf5_format.hpp"
#include "io/hdf5_util.hpp"

namespace pltrack::io {
namespace {

constexpr std::size_t kChunkEvents = 1 << 16;
constexpr std::array<const char*, 4> kColumns = {"events/t", "events/x", "events/y", "events/p"};

// A name for the filters DSEC and its tools use, for the message that says
// which one this libhdf5 lacks.
std::string filter_label(H5Z_filter_t id, const char* stored_name) {
  std::string label = "filter " + std::to_string(id);
  const char* known = id == 32001 ? "Blosc" : id == 32004 ? "LZ4" : id == 32008 ? "bitshuffle" : id == 32015 ? "Zstandard" : "";
  const std::string name = *stored_name ? stored_name : known;
  return name.empty() ? label : label + " (" + name + ")";
}

class Hdf5Reader final : public FileReader {
 public:
  Hdf5Reader(const std::string& path, const ReaderOptions& options)
      : FileReader(path, options, Format::Hdf5, kHdf5DefaultSensor) {
    h5::QuietErrors quiet;
    file_h5_ = h5::Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file_h5_.valid()) validator_.fail(byte_at(0), "not a readable HDF5 file (" + h5::last_error() + ")");
    validator_.set_sensor(options.sensor.value_or(stored_sensor()));
    t_offset_ = read_t_offset();
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      columns_[c] = open_column(c);
      buf_[c].resize(static_cast<std::size_t>(std::min<std::uint64_t>(size_, kChunkEvents)));
    }
  }

  bool next_batch(EventBatch& out, std::size_t max_events) override {
    out.clear();
    while (out.size() < max_events) {
      if (pos_ == len_ && !refill()) break;
      const std::uint64_t index = next_ - (len_ - pos_);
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
  SensorSize stored_sensor() {
    const auto attribute = [&](const char* name) -> int {
      if (H5Aexists(file_h5_.get(), name) <= 0) return 0;
      h5::Handle a(H5Aopen(file_h5_.get(), name, H5P_DEFAULT), H5Aclose);
      int v = 0;
      if (!a.valid() || H5Aread(a.get(), H5T_NATIVE_INT, &v) < 0) {
        validator_.fail(std::string("attribute ") + name, "cannot be read as an integer (" + h5::last_error() + ")");
      }
      return v;
    };
    const int w = attribute("width"), h = attribute("height");
    if (w == 0 && h == 0) return kHdf5DefaultSensor;
    if (w < 1 || h < 1 || w > kHdf5MaxSide || h > kHdf5MaxSide) {
      validator_.fail("attributes width, height", "bad sensor size " + std::to_string(w) + "x" + std::to_string(h));
    }
    return SensorSize{w, h};
  }

  Micros read_t_offset() {
    if (H5Lexists(file_h5_.get(), "t_offset", H5P_DEFAULT) <= 0) return 0;  // DSEC always has one; others may not
    h5::Handle d(H5Dopen2(file_h5_.get(), "t_offset", H5P_DEFAULT), H5Dclose);
    h5::Handle space(d.valid() ? H5Dget_space(d.get()) : H5I_INVALID_HID, H5Sclose);
    Micros v = 0;
    if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1 ||
        H5Dread(d.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) < 0) {
      validator_.fail("dataset t_offset", "must be one integer, microseconds (" + h5::last_error() + ")");
    }
    return v;
  }

  h5::Handle open_column(std::size_t column) {
    const char* name = kColumns[column];
    const std::string where = std::string("dataset ") + name;
    // H5Lexists fails (< 0) rather than saying false when the group is missing.
    if (H5Lexists(file_h5_.get(), "events", H5P_DEFAULT) <= 0 || H5Lexists(file_h5_.get(), name, H5P_DEFAULT) <= 0) {
      validator_.fail(where, "missing (expected the DSEC layout: events/t, events/x, events/y, events/p)");
    }
    h5::Handle d(H5Dopen2(file_h5_.get(), name, H5P_DEFAULT), H5Dclose);
    if (!d.valid()) validator_.fail(where, "cannot be opened (" + h5::last_error() + ")");
    h5::Handle type(H5Dget_type(d.get()), H5Tclose);
    if (!type.valid() || H5Tget_class(type.get()) != H5T_INTEGER) validator_.fail(where, "is not an integer dataset");
    h5::Handle space(H5Dget_space(d.get()), H5Sclose);
    hsize_t n = 0;
    if (!space.valid() || H5Sget_simple_extent_ndims(space.get()) != 1 ||
        H5Sget_simple_extent_dims(space.get(), &n, nullptr) != 1) {
      validator_.fail(where, "is not one-dimensional");
    }
    if (column == 0) {
      size_ = n;
    } else if (n != size_) {
      validator_.fail(where, "has " + std::to_string(n) + " entries, events/t has " + std::to_string(size_));
    }
    check_filters(d, where);
    return d;
  }

  // A compressed dataset whose filter this libhdf5 lacks fails on the first
  // read with a generic message; say which filter instead, before reading.
  void check_filters(const h5::Handle& d, const std::string& where) {
    h5::Handle plist(H5Dget_create_plist(d.get()), H5Pclose);
    const int n = plist.valid() ? H5Pget_nfilters(plist.get()) : 0;
    for (int i = 0; i < n; ++i) {
      unsigned flags = 0, config = 0;
      std::size_t values = 0;
      char name[64] = {};
      const H5Z_filter_t id =
          H5Pget_filter2(plist.get(), static_cast<unsigned>(i), &flags, &values, nullptr, sizeof name, name, &config);
      if (id < 0 || H5Zfilter_avail(id) <= 0) {
        validator_.fail(where, "compressed with " + filter_label(id, name) +
                                   ", which this libhdf5 does not have (repack it with gzip: h5repack -f GZIP=4 in.h5 out.h5)");
      }
    }
  }

  bool refill() {
    if (next_ == size_) return false;
    h5::QuietErrors quiet;
    hsize_t start = next_, count = std::min<std::uint64_t>(size_ - next_, kChunkEvents);
    h5::Handle memory(H5Screate_simple(1, &count, nullptr), H5Sclose);
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      h5::Handle space(H5Dget_space(columns_[c].get()), H5Sclose);
      if (!space.valid() || H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr) < 0 ||
          H5Dread(columns_[c].get(), H5T_NATIVE_INT64, memory.get(), space.get(), H5P_DEFAULT, buf_[c].data()) < 0) {
        validator_.fail("event " + std::to_string(next_),
                        std::string("cannot read ") + kColumns[c] + " (" + h5::last_error() + ")");
      }
    }
    pos_ = 0;
    len_ = static_cast<std::size_t>(count);
    next_ += count;
    return true;
  }

  h5::Handle file_h5_;
  std::array<h5::Handle, 4> columns_;
  std::array<std::vector<std::int64_t>, 4> buf_;  // t, x, y, p, converted by libhdf5 from the stored types
  Micros t_offset_ = 0;
  std::uint64_t size_ = 0;  // events in the file
  std::uint64_t next_ = 0;  // index of the first event not yet in buf_
  std::size_t pos_ = 0, len_ = 0;
};

}  // namespace

std::unique_ptr<EventReader> open_hdf5_reader(const std::string& path, const ReaderOptions& options) {
  return std::make_unique<Hdf5Reader>(path, options);
}

}  // namespace pltrack::io
