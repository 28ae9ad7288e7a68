// The HDF5 (DSEC layout) writer: extendible chunked datasets, appended to
// batch by batch, in a temporary file renamed onto the target in finish().
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/file.hpp"
#include "io/hdf5_format.hpp"
#include "io/hdf5_util.hpp"

namespace pltrack::io {
namespace {

constexpr hsize_t kChunkEvents = 1 << 16;
constexpr hsize_t kChunkMillis = 1 << 12;

class Hdf5Writer final : public EventWriter {
 public:
  Hdf5Writer(const std::string& path, SensorSize sensor)
      : path_(path), tmp_path_(temporary_path(path)), sensor_(sensor) {
    // HDF5 needs a file it can seek in, and the temporary file renamed onto a
    // device would replace the device (io::is_special_file).
    if (is_special_file(path)) throw std::runtime_error(path + ": an HDF5 file cannot be written to a device or pipe");
    if (sensor.width < 1 || sensor.height < 1 || sensor.width > kHdf5MaxSide || sensor.height > kHdf5MaxSide) {
      throw std::runtime_error(path + ": sensor " + std::to_string(sensor.width) + "x" + std::to_string(sensor.height) +
                               " does not fit 16-bit coordinates");
    }
    h5::QuietErrors quiet;
    // libhdf5 writes by name: a named temporary, and those of killed runs go first.
    remove_stale_temporaries(path);
    file_ = h5::Handle(H5Fcreate(tmp_path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    check(file_.valid(), "cannot create the file");
    write_attribute("width", sensor.width);
    write_attribute("height", sensor.height);
    h5::Handle group(H5Gcreate2(file_.get(), "events", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    check(group.valid(), "cannot create group events");
    t_ = column(group.get(), "t", H5T_STD_U32LE, kChunkEvents);
    x_ = column(group.get(), "x", H5T_STD_U16LE, kChunkEvents);
    y_ = column(group.get(), "y", H5T_STD_U16LE, kChunkEvents);
    p_ = column(group.get(), "p", H5T_STD_U8LE, kChunkEvents);
    ms_to_idx_ = column(file_.get(), "ms_to_idx", H5T_STD_U64LE, kChunkMillis);
  }

  ~Hdf5Writer() override {
    if (committed_) return;
    close_datasets();
    file_.reset();
    std::remove(tmp_path_.c_str());
  }

  void write(const EventBatch& b) override {
    if (b.empty()) return;
    if (written_ == 0) t_offset_ = last_t_ = b.t[0];
    const std::size_t n = b.size();
    t_buf_.resize(n);
    ms_buf_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const Micros dt = b.t[i] - t_offset_;
      if (b.t[i] < last_t_ || dt > Micros{std::numeric_limits<std::uint32_t>::max()} || b.x[i] >= sensor_.width ||
          b.y[i] >= sensor_.height) {
        throw std::runtime_error(path_ + ": event " + std::to_string(written_ + i) +
                                 " cannot be stored (outside the sensor, backwards in time, or more than 71 minutes "
                                 "after the first: events/t is uint32 microseconds)");
      }
      last_t_ = b.t[i];
      t_buf_[i] = static_cast<std::uint32_t>(dt);
      // Every millisecond up to this event's starts at this event at the latest.
      for (; next_ms_ * 1000 <= dt; ++next_ms_) ms_buf_.push_back(written_ + i);
    }
    h5::QuietErrors quiet;
    append(t_, H5T_NATIVE_UINT32, t_buf_.data(), n, written_);
    append(x_, H5T_NATIVE_UINT16, b.x.data(), n, written_);
    append(y_, H5T_NATIVE_UINT16, b.y.data(), n, written_);
    append(p_, H5T_NATIVE_UINT8, b.p.data(), n, written_);
    append(ms_to_idx_, H5T_NATIVE_UINT64, ms_buf_.data(), ms_buf_.size(), millis_);
    written_ += n;
    millis_ += ms_buf_.size();
  }

  void finish() override {
    h5::QuietErrors quiet;
    h5::Handle scalar(H5Screate(H5S_SCALAR), H5Sclose);
    h5::Handle d(H5Dcreate2(file_.get(), "t_offset", H5T_STD_I64LE, scalar.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose);
    check(d.valid() && H5Dwrite(d.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &t_offset_) >= 0,
          "cannot write t_offset");
    d.reset();
    close_datasets();
    check(H5Fclose(file_.release()) >= 0, "cannot finish the file");
    if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
      throw std::runtime_error(path_ + ": cannot rename the temporary file");
    }
    committed_ = true;
  }

 private:
  void check(bool ok, const std::string& what) const {
    if (!ok) throw std::runtime_error(path_ + ": " + what + " (" + h5::last_error() + ")");
  }

  void close_datasets() {
    for (h5::Handle* d : {&t_, &x_, &y_, &p_, &ms_to_idx_}) d->reset();
  }

  void write_attribute(const char* name, int value) {
    h5::Handle scalar(H5Screate(H5S_SCALAR), H5Sclose);
    h5::Handle a(H5Acreate2(file_.get(), name, H5T_STD_I32LE, scalar.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    check(a.valid() && H5Awrite(a.get(), H5T_NATIVE_INT, &value) >= 0, std::string("cannot write attribute ") + name);
  }

  // An empty 1-D dataset that grows without limit, shuffled and gzipped.
  h5::Handle column(hid_t parent, const char* name, hid_t type, hsize_t chunk) {
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED;
    h5::Handle space(H5Screate_simple(1, &zero, &unlimited), H5Sclose);
    h5::Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    check(plist.valid() && H5Pset_chunk(plist.get(), 1, &chunk) >= 0 && H5Pset_shuffle(plist.get()) >= 0 &&
              H5Pset_deflate(plist.get(), 1) >= 0,
          "cannot set up chunked gzip compression");
    h5::Handle d(H5Dcreate2(parent, name, type, space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT), H5Dclose);
    check(d.valid(), std::string("cannot create dataset ") + name);
    return d;
  }

  void append(const h5::Handle& d, hid_t memory_type, const void* data, std::size_t n, std::uint64_t at) {
    if (n == 0) return;
    const hsize_t start = at, count = n, size = at + n;
    check(H5Dset_extent(d.get(), &size) >= 0, "cannot extend a dataset");
    h5::Handle space(H5Dget_space(d.get()), H5Sclose);
    h5::Handle memory(H5Screate_simple(1, &count, nullptr), H5Sclose);
    check(space.valid() && H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr) >= 0 &&
              H5Dwrite(d.get(), memory_type, memory.get(), space.get(), H5P_DEFAULT, data) >= 0,
          "cannot write events");
  }

  std::string path_, tmp_path_;
  SensorSize sensor_;
  h5::Handle file_, t_, x_, y_, p_, ms_to_idx_;
  Micros t_offset_ = 0, last_t_ = 0;
  std::uint64_t written_ = 0, millis_ = 0;
  std::int64_t next_ms_ = 0;  // the first millisecond not yet in ms_to_idx
  std::vector<std::uint32_t> t_buf_;
  std::vector<std::uint64_t> ms_buf_;
  bool committed_ = false;
};

}  // namespace

std::unique_ptr<EventWriter> open_hdf5_writer(const std::string& path, SensorSize sensor) {
  return std::make_unique<Hdf5Writer>(path, sensor);
}

}  // namespace pltrack::io
