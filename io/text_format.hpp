// The text format: one event per line, "t x y p", t in decimal seconds.
// Blank lines and lines starting with '#' are ignored.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "io/reader.hpp"
#include "io/writer.hpp"

namespace pltrack::io {

// Decimal seconds -> integer microseconds, exactly from the digits: more
// than 6 decimals are rounded to the nearest microsecond, halves up.
// Accepts "123", "123.", "123.4567891", ".5"; rejects signs, exponents and
// anything else (nullopt).
std::optional<Micros> parse_decimal_seconds(std::string_view s);

// One line of the format, read by the general parser: an event (its
// coordinates not yet checked against the sensor), a blank or comment line
// to skip, or what is wrong with it (the reader adds the file and line).
struct PlainTextEvent {
  Micros t = 0;
  std::int64_t x = 0, y = 0;
  std::uint8_t p = 0;
};
struct TextLine {
  enum Kind { Event, Skip, Error } kind = Skip;
  PlainTextEvent event;
  std::string error;
};
TextLine parse_text_line(std::string_view line);

// The common line, "t x y p" with single-token fields and nothing unusual
// (digits-only coordinates of at most 9 digits, p one of 0, 1, -1, spaces,
// tabs or '\r' between and after), read in one pass: the reader's fast
// path. nullopt for every other line, which the reader's general parser
// then reads or reports. Where it gives an event, parse_text_line gives
// the same one (tests/io/test_text.cpp checks that on random lines).
std::optional<PlainTextEvent> parse_plain_text_line(std::string_view line);

// "123.456789": the writer's canonical form, which the parser reads back exactly.
std::string format_seconds(Micros t);

std::unique_ptr<EventReader> open_text_reader(const std::string& path, const ReaderOptions& options);
std::unique_ptr<EventWriter> open_text_writer(const std::string& path, SensorSize sensor);

}  // namespace pltrack::io
