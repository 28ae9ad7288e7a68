// The project's binary event format (".bin"), fast to read and write.
//
//   header, 24 bytes, little endian:
//     char[8]  magic "PLTRKEV1"
//     uint16   sensor width   (1..4096)
//     uint16   sensor height  (1..2048)
//     uint32   flags, 0
//     int64    t_base, microseconds
//   then one uint64 (little endian) per event:
//     bits  0..39  t - t_base, microseconds (up to about 12.7 days)
//     bits 40..51  x
//     bits 52..62  y
//     bit  63      polarity
// Events are in time order; the file size is 24 + 8 n bytes.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "io/reader.hpp"
#include "io/writer.hpp"

namespace pltrack::io {

inline constexpr char kBinaryMagic[8] = {'P', 'L', 'T', 'R', 'K', 'E', 'V', '1'};
inline constexpr std::size_t kBinaryHeaderBytes = 24;
inline constexpr int kBinaryMaxWidth = 4096;
inline constexpr int kBinaryMaxHeight = 2048;
inline constexpr std::uint64_t kBinaryMaxDt = (std::uint64_t{1} << 40) - 1;

std::unique_ptr<EventReader> open_binary_reader(const std::string& path, const ReaderOptions& options);
std::unique_ptr<EventWriter> open_binary_writer(const std::string& path, SensorSize sensor);

}  // namespace pltrack::io
