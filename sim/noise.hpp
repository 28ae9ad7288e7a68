// Sensor noise that does not come from the scene: background activity
// (random events at a rate per pixel, both polarities) and hot pixels
// (a few pixels that fire at a high rate).
#pragma once

#include <cstdint>
#include <vector>

#include "core/events.hpp"
#include "sim/random.hpp"

namespace pltrack::sim {

struct NoiseModel {
  double rate_hz = 0.1;      // background activity, events per pixel per second
  int hot_pixels = 4;
  double hot_rate_hz = 50.0; // events per second of each hot pixel
};

class NoiseSource {
 public:
  NoiseSource(SensorSize sensor, const NoiseModel& model, std::uint64_t seed);
  // Appends every noise event with t < t_end that was not produced yet.
  void generate_until(Micros t_end, std::vector<Event>& out);
  std::uint64_t produced() const { return produced_; }
  // The hot pixels (x, y), for tests.
  std::vector<std::uint32_t> hot_pixels() const;

 private:
  struct Stream1 {
    Rng rng;
    double rate_per_us;
    double next_us;  // time of the next event
    std::int64_t pixel;  // -1: a random pixel per event (background activity)
  };
  void advance(Stream1& s);

  SensorSize sensor_;
  std::vector<Stream1> streams_;
  std::uint64_t produced_ = 0;
};

}  // namespace pltrack::sim
