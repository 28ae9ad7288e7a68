// The figures of an event file (`pltrack info`, pltrack.info() in Python):
// format, sensor, events, ON events, sum x, sum y, first and last time,
// what --drop-invalid dropped.
#pragma once

#include <string>

#include "io/reader.hpp"

namespace pltrack::io {

// Reads the whole file; one JSON object. Throws InputError on bad input.
std::string info_json(const std::string& path, const ReaderOptions& options = {});

}  // namespace pltrack::io
