// Shared pieces of the benchmarks: where the data is, and loading a whole
// recording into memory once so that only the tracker is timed.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/batching.hpp"
#include "io/reader.hpp"
#include "core/events.hpp"

namespace pltrack::bench {

inline std::string data_file(const std::string& name) {
  const char* env = std::getenv("PLTRACK_DATA_DIR");
  const std::filesystem::path dir =
      env && *env ? std::filesystem::path(env) : std::filesystem::path(PLTRACK_SOURCE_DIR) / ".." / "shared" / "data";
  return (dir / name).string();
}

struct Recording {
  EventBatch events;
  SensorSize sensor;
  bool ok = false;
};

inline Recording load(const std::string& path, const io::ReaderOptions& options = {}) {
  Recording r;
  if (!std::filesystem::exists(path)) return r;
  auto reader = io::open_events(path, options);
  EventBatch b;
  while (reader->next_batch(b, kDefaultReadChunk)) {
    for (std::size_t i = 0; i < b.size(); ++i) r.events.push_back(b[i]);
  }
  r.sensor = reader->sensor();
  r.ok = true;
  return r;
}

}  // namespace pltrack::bench
