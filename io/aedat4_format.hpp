// AEDAT 4.0 (iniVation DV):
//   "#!AER-DAT4.0\r\n"
//   int32 n, then n bytes: FlatBuffer IOHeader ("IOHE"):
//     0 compression: int32 (0 none, 1 LZ4, 2 LZ4_HIGH, 3 ZSTD, 4 ZSTD_HIGH)
//     1 dataTablePosition: int64 (-1: none)
//     2 infoNode: string, XML listing the streams:
//       <node name="outInfo"><node name="0"><attr key="typeIdentifier">EVTS</attr>
//         <node name="info"><attr key="sizeX">346</attr><attr key="sizeY">260</attr>...
//   packets up to dataTablePosition (or the end of the file):
//     int32 stream id, int32 n, n bytes: a size-prefixed FlatBuffer,
//     compressed per packet (LZ4 frame / Zstandard frame) as the header says.
//   EVTS packets: table EventPacket { elements: [Event] }, struct Event
//     { int64 timestamp (us); int16 x; int16 y; bool on; 3 bytes padding } (16 bytes).
// The first EVTS stream is read; packets of other streams (frames, IMU,
// triggers, further event streams) are skipped without being read.
// Limits: IO header <= 16 MiB, packet <= 64 MiB compressed and decompressed.
#pragma once

#include <memory>
#include <string>

#include "io/reader.hpp"

namespace pltrack::io {

inline constexpr char kAedat4Magic[] = "#!AER-DAT4.0\r\n";
inline constexpr std::size_t kAedat4MagicBytes = 14;
inline constexpr std::uint64_t kAedat4MaxHeaderBytes = 16u << 20;
inline constexpr std::uint64_t kAedat4MaxPacketBytes = 64u << 20;

std::unique_ptr<EventReader> open_aedat4_reader(const std::string& path, const ReaderOptions& options);

}  // namespace pltrack::io
