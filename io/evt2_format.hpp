// Prophesee RAW, EVT 2.0: a '%' text header (io/prophesee_header.hpp), then
// 32-bit little-endian words, type in bits 31..28:
//   0x0 CD_OFF / 0x1 CD_ON : bits 27..22 time (6 LSB), 21..11 x, 10..0 y
//   0x8 EVT_TIME_HIGH      : bits 27..0 = time bits 33..6
//   0xA EXT_TRIGGER, 0xE OTHERS, 0xF CONTINUED: skipped
//   any other type         : InputError (reserved)
// The 34-bit time wraps after about 4.8 hours; a time-high word more than
// half the range below the previous one counts as a wrap, so times are
// extended to 64 bits monotonically. A small step back is left to the
// validator (time going backwards).
#pragma once

#include <memory>
#include <string>

#include "io/reader.hpp"

namespace pltrack::io {

std::unique_ptr<EventReader> open_evt2_reader(const std::string& path, const ReaderOptions& options);

}  // namespace pltrack::io
