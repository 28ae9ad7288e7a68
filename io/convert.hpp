// Copying an event file into another format: the one loop behind
// `pltrack convert`, and the round-trip tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "core/batching.hpp"
#include "io/reader.hpp"

namespace pltrack::io {

struct ConvertResult {
  std::uint64_t events = 0;  // events written
  SensorSize sensor;
  Format format = Format::Text;  // of the input
  ReadCounts counts;             // of the input (what --drop-invalid dropped)
};

// Reads `in` (any format) and writes `out` (format from the extension). The
// writer only replaces `out` at the end: an error before leaves an existing
// file there untouched.
// `progress`, if set, is called after every batch with the events written so far.
ConvertResult convert_events(const std::string& in, const std::string& out, const ReaderOptions& options = {},
                             std::size_t batch = kDefaultReadChunk,
                             const std::function<void(std::uint64_t events)>& progress = {});

}  // namespace pltrack::io
