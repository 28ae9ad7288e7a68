// Event types shared by every module: the one vocabulary that readers,
// simulator, filters and trackers speak.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace pltrack {

// Event time, in integer microseconds. Every time comparison on raw events is
// done in this type, so it is exact on every device.
using Micros = std::int64_t;

// "Never": old enough that t - kNever cannot overflow for any real t and
// every age test against it fails.
inline constexpr Micros kNever = std::numeric_limits<Micros>::min() / 4;

struct Event {
  Micros t = 0;
  std::uint16_t x = 0;
  std::uint16_t y = 0;
  std::uint8_t p = 0;  // 1 = ON (brightness increase), 0 = OFF
  friend bool operator==(const Event&, const Event&) = default;
};

struct SensorSize {
  int width = 346;  // DAVIS346, the default sensor
  int height = 260;
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  friend bool operator==(const SensorSize&, const SensorSize&) = default;
};

// Structure of arrays: what readers fill, what kernels upload.
struct EventBatch {
  std::vector<Micros> t;
  std::vector<std::uint16_t> x;
  std::vector<std::uint16_t> y;
  std::vector<std::uint8_t> p;
  // A time the stream has passed by the end of this batch: every later
  // event is at or after it (a format's time-only words, io::ReaderOptions::
  // time_markers); kNever: none known. A batch may hold only this.
  Micros time_floor = kNever;

  std::size_t size() const { return t.size(); }
  bool empty() const { return t.empty(); }
  void clear() {
    t.clear();
    x.clear();
    y.clear();
    p.clear();
    time_floor = kNever;
  }
  void reserve(std::size_t n) {
    t.reserve(n);
    x.reserve(n);
    y.reserve(n);
    p.reserve(n);
  }
  void push_back(const Event& e) {
    t.push_back(e.t);
    x.push_back(e.x);
    y.push_back(e.y);
    p.push_back(e.p);
  }
  Event operator[](std::size_t i) const { return Event{t[i], x[i], y[i], p[i]}; }
};

}  // namespace pltrack
