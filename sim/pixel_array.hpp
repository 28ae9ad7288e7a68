// The event camera's pixels: each compares its log intensity with the level
// at its last event and fires an event each time the difference crosses its
// contrast threshold (ON up, OFF down). Thresholds vary from pixel to pixel
// (mismatch); a pixel cannot fire again within the refractory period.
#pragma once

#include <cstdint>
#include <vector>

#include "core/events.hpp"

namespace pltrack::sim {

struct PixelModel {
  double threshold_on = 0.25;    // mean ON contrast threshold, log units
  double threshold_off = 0.25;   // mean OFF contrast threshold
  double threshold_sigma = 0.03; // per-pixel standard deviation of both
  double threshold_min = 0.05;   // floor of a pixel's threshold
  Micros refractory_us = 100;    // no event within this time of the pixel's last one
};

class PixelArray {
 public:
  // `initial` is the log intensity of every pixel at time 0. Each pixel's
  // starting reference level lies at a random point between its thresholds,
  // as in a sensor that has been running for a while.
  PixelArray(SensorSize sensor, const PixelModel& model, std::uint64_t seed, const std::vector<double>& initial);

  // The log intensity of `pixel` went linearly from its last value (at t0)
  // to `value` (at t1). Appends its events, with crossing times interpolated
  // linearly inside [t0, t1), in time order.
  void update(std::uint32_t pixel, double value, Micros t0, Micros t1, std::vector<Event>& out);

  double threshold_on(std::uint32_t pixel) const { return on_[pixel]; }
  double threshold_off(std::uint32_t pixel) const { return off_[pixel]; }
  // Events suppressed by the refractory period so far.
  std::uint64_t refractory_drops() const { return refractory_drops_; }

 private:
  int width_;
  Micros refractory_us_;
  std::vector<double> level_;  // log intensity at the last evaluation
  std::vector<double> ref_;    // reference level (at the last event)
  std::vector<double> on_, off_;
  std::vector<Micros> last_event_;
  std::uint64_t refractory_drops_ = 0;
};

}  // namespace pltrack::sim
