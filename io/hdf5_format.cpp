// HDF5 detection, which every build has, and the factories: the reader and
// writer where libhdf5 was found (PLTRACK_HAVE_HDF5), a clear error where not.
#include "io/hdf5_format.hpp"

#include <cstring>
#include <stdexcept>

namespace pltrack::io {

bool has_hdf5_signature(const std::string& head) {
  static constexpr char kSignature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  for (std::size_t at = 0; at + sizeof kSignature <= head.size(); at = at == 0 ? 512 : 2 * at) {
    if (std::memcmp(head.data() + at, kSignature, sizeof kSignature) == 0) return true;
  }
  return false;
}

#ifndef PLTRACK_HAVE_HDF5
std::unique_ptr<EventReader> open_hdf5_reader(const std::string& path, const ReaderOptions&) {
  throw InputError(path + ": byte 0: an HDF5 file, but this pltrack was built without HDF5 (install libhdf5-dev and rebuild)");
}

std::unique_ptr<EventReader> open_hdf5_pipe_reader(const std::string& path, const ReaderOptions& options) {
  return open_hdf5_reader(path, options);
}

std::unique_ptr<EventWriter> open_hdf5_writer(const std::string& path, SensorSize) {
  throw std::runtime_error(path + ": this pltrack was built without HDF5 (install libhdf5-dev and rebuild)");
}
#endif

}  // namespace pltrack::io
