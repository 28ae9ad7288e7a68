// Prophesee RAW, EVT 3.0: a '%' text header (io/prophesee_header.hpp), then
// 16-bit little-endian words, type in bits 15..12. The decoder keeps state:
//   0x0 EVT_ADDR_Y   : bits 10..0 y (bit 11 system type, ignored)
//   0x2 EVT_ADDR_X   : one event at x = bits 10..0, polarity bit 11
//   0x3 VECT_BASE_X  : base x = bits 10..0, polarity bit 11
//   0x4 VECT_12      : events at base x + i for each set bit i of 11..0; base x += 12
//   0x5 VECT_8       : events at base x + i for each set bit i of 7..0; base x += 8
//   0x6 EVT_TIME_LOW : time bits 11..0
//   0x8 EVT_TIME_HIGH: time bits 23..12
//   0x7 CONTINUED_4, 0xA EXT_TRIGGER, 0xE OTHERS, 0xF CONTINUED_12: skipped
//   any other type   : InputError (reserved)
// The 24-bit time wraps every 16.8 s; a time-high word more than half the
// range below the previous one counts as a wrap (times are extended to 64
// bits monotonically). Events before the first time-high word or the first
// EVT_ADDR_Y, and vectors without a VECT_BASE_X, are errors (dropped and
// counted as dropped_incomplete with drop_invalid).
#pragma once

#include <memory>
#include <string>

#include "io/reader.hpp"

namespace pltrack::io {

std::unique_ptr<EventReader> open_evt3_reader(const std::string& path, const ReaderOptions& options);

}  // namespace pltrack::io
