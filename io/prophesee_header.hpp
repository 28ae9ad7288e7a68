// The text header of Prophesee RAW files (EVT 2.0 / EVT 3.0): lines
// starting with '%' before the binary event words.
//
//   % date 2020-09-25 07:48:29
//   % evt 3.0                          (older files)
//   % format EVT3;height=720;width=1280 (newer files)
//   % geometry 1280x720
//   % plugin_name hal_plugin_gen41_evk3
//   % end                              (optional: the header ends after it)
//
// The header ends at the first line that does not start with '%', or right
// after "% end". It is at most kPropheseeMaxHeaderBytes long.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "io/file.hpp"
#include "io/reader.hpp"

namespace pltrack::io {

inline constexpr std::size_t kPropheseeMaxHeaderBytes = 64 * 1024;
// EVT 2.0 and 3.0 address at most 2048 x 2048 pixels (11-bit coordinates).
inline constexpr int kPropheseeMaxSize = 2048;

struct PropheseeHeader {
  std::optional<Format> format;      // Evt2 / Evt3, nullopt: no version line
  std::string encoding;              // the version as written ("3.0", "EVT21", ...)
  std::optional<SensorSize> sensor;  // geometry, format width/height, or the plugin's camera
  std::uint64_t data_offset = 0;     // first byte of the event words
};

// Parses the header from the bytes at the start of a file (`head` may be
// only the first part of it). Throws InputError (naming `path` and the
// byte offset) for a malformed or oversized header, an unsupported
// encoding (EVT 2.1, ...) or a bad geometry.
PropheseeHeader parse_prophesee_header(std::string_view head, bool complete, const std::string& path);

// Reads and parses the header of an open file, leaves `file` at data_offset.
PropheseeHeader read_prophesee_header(InputFile& file);

// The sensor to decode with: options.sensor, else the header's, else
// InputError asking for --sensor.
SensorSize prophesee_sensor_size(const PropheseeHeader& h, const ReaderOptions& options, const std::string& path);

// The sensor size of a Prophesee camera from its HAL plugin name
// ("hal_plugin_gen41_evk3" -> 1280x720), nullopt if unknown.
std::optional<SensorSize> prophesee_plugin_sensor(std::string_view plugin);

}  // namespace pltrack::io
