// Helpers of the io tests: write bytes to a file, read a whole file back
// through the one reader interface, expect an InputError with given parts.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "core/batching.hpp"
#include "io/reader.hpp"
#include "core/events.hpp"

namespace pltrack::test {

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(f.good()) << path;
}

inline std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct ReadResult {
  std::vector<Event> events;
  SensorSize sensor;
  io::Format format = io::Format::Text;
  io::ReadCounts counts;
};

// Reads everything, in batches of `batch` events (small batches exercise
// the readers' resumption inside a chunk, a vector or a packet).
inline ReadResult read_all(const std::string& path, const io::ReaderOptions& o = {}, std::size_t batch = kDefaultReadChunk) {
  auto r = io::open_events(path, o);
  ReadResult out;
  EventBatch b;
  while (r->next_batch(b, batch)) {
    EXPECT_LE(b.size(), batch);
    for (std::size_t i = 0; i < b.size(); ++i) out.events.push_back(b[i]);
  }
  out.sensor = r->sensor();
  out.format = r->format();
  out.counts = r->counts();
  return out;
}

// The figures of the shared data README.
struct Figures {
  std::uint64_t n = 0, on = 0, sum_x = 0, sum_y = 0;
  friend bool operator==(const Figures&, const Figures&) = default;
};
inline std::ostream& operator<<(std::ostream& os, const Figures& f) {
  return os << "{n " << f.n << ", on " << f.on << ", sum_x " << f.sum_x << ", sum_y " << f.sum_y << "}";
}
inline Figures figures(const std::vector<Event>& ev) {
  Figures f;
  for (const auto& e : ev) {
    ++f.n;
    f.on += e.p;
    f.sum_x += e.x;
    f.sum_y += e.y;
  }
  return f;
}

// Runs `f`, expects an io::InputError whose message contains every part.
inline void expect_input_error(const std::function<void()>& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown (expected one mentioning \"" << *parts.begin() << "\")";
  } catch (const io::InputError& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "\"" << p << "\" not in: " << msg;
  }
}

// Reads a whole file, expecting an InputError naming the file and the parts.
inline void expect_read_error(const std::string& path, std::initializer_list<std::string> parts,
                              const io::ReaderOptions& o = {}) {
  try {
    read_all(path, o);
    ADD_FAILURE() << path << ": no InputError thrown";
  } catch (const io::InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << "message does not start with the file name: " << msg;
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "\"" << p << "\" not in: " << msg;
  }
}

}  // namespace pltrack::test
