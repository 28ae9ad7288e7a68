// The DSEC layout's columns through libhdf5 in this process: open the file,
// check the layout (sensor attributes, t_offset, four 1-D integer datasets
// of one length, filters this libhdf5 has), then read hyperslabs of
// kHdf5ChunkEvents per dataset, so memory stays bounded on any file.
#include <algorithm>
#include <string>

#include "io/hdf5_columns.hpp"
#include "io/hdf5_format.hpp"
#include "io/hdf5_util.hpp"

namespace pltrack::io {
namespace {

constexpr std::array<const char*, 4> kColumns = {"events/t", "events/x", "events/y", "events/p"};

[[noreturn]] void fail(std::string where, std::string what) { throw Hdf5Failure{std::move(where), std::move(what)}; }

// A name for the filters DSEC and its tools use, for the message that says
// which one this libhdf5 lacks.
std::string filter_label(H5Z_filter_t id, const char* stored_name) {
  std::string label = "filter " + std::to_string(id);
  const char* known = id == 32001 ? "Blosc" : id == 32004 ? "LZ4" : id == 32008 ? "bitshuffle" : id == 32015 ? "Zstandard" : "";
  const std::string name = *stored_name ? stored_name : known;
  return name.empty() ? label : label + " (" + name + ")";
}

class LocalColumns final : public Hdf5Columns {
 public:
  explicit LocalColumns(const std::string& path) {
    h5::QuietErrors quiet;
    file_ = h5::Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file_.valid()) fail("byte 0", "not a readable HDF5 file (" + h5::last_error() + ")");
    header_.stored = stored_sensor();
    header_.t_offset = read_t_offset();
    for (std::size_t c = 0; c < kColumns.size(); ++c) columns_[c] = open_column(c);
  }

  const Hdf5Header& header() const override { return header_; }

  bool next_chunk(Hdf5Chunk& chunk) override {
    if (next_ == header_.size) return false;
    h5::QuietErrors quiet;
    hsize_t start = next_, count = std::min<std::uint64_t>(header_.size - next_, kHdf5ChunkEvents);
    h5::Handle memory(H5Screate_simple(1, &count, nullptr), H5Sclose);
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      chunk[c].resize(static_cast<std::size_t>(count));
      h5::Handle space(H5Dget_space(columns_[c].get()), H5Sclose);
      if (!space.valid() || H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr) < 0 ||
          H5Dread(columns_[c].get(), H5T_NATIVE_INT64, memory.get(), space.get(), H5P_DEFAULT, chunk[c].data()) < 0) {
        fail("event " + std::to_string(next_), std::string("cannot read ") + kColumns[c] + " (" + h5::last_error() + ")");
      }
    }
    next_ += count;
    return true;
  }

 private:
  SensorSize stored_sensor() {
    const auto attribute = [&](const char* name) -> int {
      if (!found(H5Aexists(file_.get(), name), std::string("attribute ") + name)) return 0;
      h5::Handle a(H5Aopen(file_.get(), name, H5P_DEFAULT), H5Aclose);
      int v = 0;
      if (!a.valid() || H5Aread(a.get(), H5T_NATIVE_INT, &v) < 0) {
        fail(std::string("attribute ") + name, "cannot be read as an integer (" + h5::last_error() + ")");
      }
      return v;
    };
    const int w = attribute("width"), h = attribute("height");
    if (w == 0 && h == 0) return SensorSize{0, 0};
    if (w < 1 || h < 1 || w > kHdf5MaxSide || h > kHdf5MaxSide) {
      fail("attributes width, height", "bad sensor size " + std::to_string(w) + "x" + std::to_string(h));
    }
    return SensorSize{w, h};
  }

  Micros read_t_offset() {
    // DSEC always has one; others may not.
    if (!found(H5Lexists(file_.get(), "t_offset", H5P_DEFAULT), "dataset t_offset")) return 0;
    h5::Handle d(H5Dopen2(file_.get(), "t_offset", H5P_DEFAULT), H5Dclose);
    h5::Handle space(d.valid() ? H5Dget_space(d.get()) : H5I_INVALID_HID, H5Sclose);
    Micros v = 0;
    if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1 ||
        H5Dread(d.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) < 0) {
      fail("dataset t_offset", "must be one integer, microseconds (" + h5::last_error() + ")");
    }
    return v;
  }

  h5::Handle open_column(std::size_t column) {
    const char* name = kColumns[column];
    const std::string where = std::string("dataset ") + name;
    // The group first: H5Lexists fails (< 0) rather than saying false for a
    // name in a group that is missing.
    if (!found(H5Lexists(file_.get(), "events", H5P_DEFAULT), "group events") ||
        !found(H5Lexists(file_.get(), name, H5P_DEFAULT), where)) {
      fail(where, "missing (expected the DSEC layout: events/t, events/x, events/y, events/p)");
    }
    h5::Handle d(H5Dopen2(file_.get(), name, H5P_DEFAULT), H5Dclose);
    if (!d.valid()) fail(where, "cannot be opened (" + h5::last_error() + ")");
    h5::Handle type(H5Dget_type(d.get()), H5Tclose);
    if (!type.valid() || H5Tget_class(type.get()) != H5T_INTEGER) fail(where, "is not an integer dataset");
    h5::Handle space(H5Dget_space(d.get()), H5Sclose);
    hsize_t n = 0;
    if (!space.valid() || H5Sget_simple_extent_ndims(space.get()) != 1 ||
        H5Sget_simple_extent_dims(space.get(), &n, nullptr) != 1) {
      fail(where, "is not one-dimensional");
    }
    if (column == 0) {
      header_.size = n;
    } else if (n != header_.size) {
      fail(where, "has " + std::to_string(n) + " entries, events/t has " + std::to_string(header_.size));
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
        fail(where, "compressed with " + filter_label(id, name) +
                        ", which this libhdf5 does not have (repack it with gzip: h5repack -f GZIP=4 in.h5 out.h5)");
      }
    }
  }

  // An H5Lexists / H5Aexists result: a failed lookup (< 0: libhdf5 out of
  // memory, a corrupt name index) is an error of its own, not "missing".
  static bool found(htri_t result, const std::string& where) {
    if (result < 0) fail(where, "cannot be looked up (" + h5::last_error() + ")");
    return result > 0;
  }

  h5::Handle file_;
  std::array<h5::Handle, 4> columns_;
  Hdf5Header header_;
  std::uint64_t next_ = 0;  // index of the first event not yet read
};

}  // namespace

std::unique_ptr<Hdf5Columns> open_local_hdf5_columns(const std::string& path) {
  return std::make_unique<LocalColumns>(path);
}

}  // namespace pltrack::io
