// The text format: one event per line, "t x y p", t in decimal seconds.
// Blank lines and lines starting with '#' are ignored.
#pragma once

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

// "123.456789": the writer's canonical form, which the parser reads back exactly.
std::string format_seconds(Micros t);

std::unique_ptr<EventReader> open_text_reader(const std::string& path, const ReaderOptions& options);
std::unique_ptr<EventWriter> open_text_writer(const std::string& path, SensorSize sensor);

}  // namespace pltrack::io
