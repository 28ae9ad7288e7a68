// Event files for the tests that run the tracker on whole streams: a file
// (or its first events) in memory, a prefix of a file written as a pltrack
// binary file, the shared recordings this build can read, and simulated
// scenarios written into a TempDir (and read back).
#pragma once

#include <algorithm>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/events.hpp"
#include "io/reader.hpp"
#include "io/writer.hpp"
#include "sim/sim_run.hpp"
#include "test_data.hpp"

namespace pltrack::test {

struct LoadedEvents {
  EventBatch events;
  SensorSize sensor;  // the reader's, after the last event
};

// The first `limit` events of a file (all of them by default), in memory.
inline LoadedEvents read_events(const std::string& path, std::size_t limit = std::numeric_limits<std::size_t>::max()) {
  auto r = io::open_events(path);
  LoadedEvents out;
  EventBatch b;
  while (out.events.size() < limit && r->next_batch(b, std::min<std::size_t>(limit - out.events.size(), 65536))) {
    for (std::size_t i = 0; i < b.size(); ++i) out.events.push_back(b[i]);
  }
  out.sensor = r->sensor();
  return out;
}

// The first n events of a file, as a pltrack binary file tmp/NAME.bin.
inline std::string prefix_file(const std::string& input, std::size_t n, const TempDir& tmp, const std::string& name) {
  auto r = io::open_events(input);
  const std::string out = tmp.file(name + ".bin");
  auto w = io::open_writer(out, r->sensor());
  EventBatch b;
  std::size_t left = n;
  while (left > 0 && r->next_batch(b, std::min<std::size_t>(left, 65536))) {
    w->write(b);
    left -= b.size();
  }
  w->finish();
  return out;
}

// Appends to a pltrack binary file one record whose x (4000) lies outside
// any sensor of the simulator: the reader fails there, deep in the file.
inline void append_record_outside_the_sensor(const std::string& bin) {
  std::ofstream out(bin, std::ios::binary | std::ios::app);
  const std::uint64_t w = (std::uint64_t{2000000} & 0xFFFFFFFFFFull) | (std::uint64_t{4000} << 40) | (std::uint64_t{10} << 52);
  for (int i = 0; i < 8; ++i) out.put(static_cast<char>(w >> (8 * i)));
}

// The shared recordings the readers of this build can read to the end, sorted.
inline std::vector<std::string> readable_shared_files() {
  std::vector<std::string> files;
  if (!std::filesystem::exists(data_dir())) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(data_dir())) {
    if (!entry.is_regular_file()) continue;
    try {
      auto r = io::open_events(entry.path().string());
      EventBatch b;
      while (r->next_batch(b, 1 << 16)) {
      }
      files.push_back(entry.path().string());
    } catch (const std::exception&) {
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Simulates `seconds` of `scenario` into tmp/FILE (events only); returns its path.
inline std::string simulate_file(const TempDir& tmp, const std::string& file, const std::string& scenario,
                                 double seconds, std::uint64_t seed = sim::SimRunOptions{}.seed) {
  sim::SimRunOptions so;
  so.scenario = scenario;
  so.seed = seed;
  so.duration_s = seconds;
  so.events_path = tmp.file(file);
  sim::simulate_files(so);
  return so.events_path;
}

// The same, read back into memory.
inline LoadedEvents simulate_events(const TempDir& tmp, const std::string& file, const std::string& scenario,
                                    double seconds, std::uint64_t seed = sim::SimRunOptions{}.seed) {
  return read_events(simulate_file(tmp, file, scenario, seconds, seed));
}

}  // namespace pltrack::test
