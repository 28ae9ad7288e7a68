// Format detection by content (never by extension) and the reader/writer factories.
#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "io/aedat4_format.hpp"
#include "io/binary_format.hpp"
#include "io/evt2_format.hpp"
#include "io/evt3_format.hpp"
#include "io/file.hpp"
#include "io/hdf5_format.hpp"
#include "io/prophesee_header.hpp"
#include "io/reader.hpp"
#include "io/text_format.hpp"
#include "io/writer.hpp"

namespace pltrack::io {

std::string_view format_name(Format f) {
  switch (f) {
    case Format::Text: return "text";
    case Format::Binary: return "binary";
    case Format::Evt2: return "evt2";
    case Format::Evt3: return "evt3";
    case Format::Aedat4: return "aedat4";
    case Format::Hdf5: return "hdf5";
  }
  return "unknown";
}

namespace {

bool starts_with(const char* data, std::size_t n, std::string_view prefix) {
  return n >= prefix.size() && std::memcmp(data, prefix.data(), prefix.size()) == 0;
}

// Text if the first bytes are printable ASCII with line breaks: a text file
// whose first line is malformed ("nan 1 1 1", "-0.5 1 1 1") then gets the
// text reader's error naming that line, not "unknown format".
bool looks_like_text(const char* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(data[i]);
    if (c == '\n' || c == '\r' || c == '\t' || (c >= 0x20 && c < 0x7f)) continue;
    return false;
  }
  return true;
}

}  // namespace

Format detect_format(const std::string& path) {
  InputFile f(path);
  std::string head(static_cast<std::size_t>(std::min<std::uint64_t>(f.size() + 1, kPropheseeMaxHeaderBytes)), '\0');
  const std::size_t n = f.read(head.data(), head.size());
  head.resize(n);
  if (n == 0) throw InputError(path + ": empty file (no events)");
  if (starts_with(head.data(), n, std::string_view(kBinaryMagic, 8))) return Format::Binary;
  if (starts_with(head.data(), n, "#!AER-DAT4.0")) return Format::Aedat4;
  if (has_hdf5_signature(head)) return Format::Hdf5;
  if (head[0] == '%') {
    const PropheseeHeader h = parse_prophesee_header(head, n < kPropheseeMaxHeaderBytes, path);
    if (h.format) return *h.format;
    throw InputError(path + ": byte 0: Prophesee RAW header without an EVT 2.0 / 3.0 version line");
  }
  if (looks_like_text(head.data(), std::min<std::size_t>(n, 4096))) return Format::Text;
  throw InputError(path + ": byte 0: unknown event file format (expected text, pltrack binary, EVT 2.0/3.0, AEDAT 4.0 or HDF5)");
}

std::unique_ptr<EventReader> open_events(const std::string& path, const ReaderOptions& options) {
  const Format f = detect_format(path);
  switch (f) {
    case Format::Text: return open_text_reader(path, options);
    case Format::Binary: return open_binary_reader(path, options);
    case Format::Evt2: return open_evt2_reader(path, options);
    case Format::Evt3: return open_evt3_reader(path, options);
    case Format::Aedat4: return open_aedat4_reader(path, options);
    case Format::Hdf5: return open_hdf5_reader(path, options);
  }
  throw InputError(path + ": unknown format");
}

std::unique_ptr<EventWriter> open_writer(const std::string& path, SensorSize sensor) {
  auto ends_with = [&](std::string_view ext) {
    return path.size() >= ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
  };
  if (ends_with(".txt")) return open_text_writer(path, sensor);
  if (ends_with(".bin")) return open_binary_writer(path, sensor);
  if (ends_with(".h5") || ends_with(".hdf5")) return open_hdf5_writer(path, sensor);
  throw std::runtime_error(path + ": unknown output extension (use .txt for text, .bin for binary, .h5 or .hdf5 for HDF5)");
}

}  // namespace pltrack::io
