// Small scenes with known answers for the simulator tests.
#pragma once

#include <cmath>

#include "sim/scene.hpp"
#include "sim/simulator.hpp"

namespace pltrack::sim::test {

// One vertical dark line (infinite), at x = x0 + speed * t, on a flat sky.
inline Scene moving_line(double speed_px_s, double contrast, double width_px = 2.0, SensorSize sensor = {64, 48},
                         double x0 = 10.0) {
  Scene s;
  s.sensor = sensor;
  LineSpec l;
  l.point = {x0, sensor.height / 2.0};
  l.angle = M_PI / 2;
  l.width_px = width_px;
  l.contrast = contrast;
  s.lines.push_back(l);
  // u = c + (P - c - T): T.x = -speed t moves the line towards +x.
  s.motion.tx = Curve();
  s.motion.tx.add(0, 0, -speed_px_s);
  s.motion.tx.add(1000, -speed_px_s * 1000, -speed_px_s);
  s.background.sky_gradient = 0;
  s.background.sky_clouds = 0;
  return s;
}

// Exact sensor: no noise, no mismatch, no refractory period.
inline SensorSettings ideal_sensor(double threshold = 0.25) {
  SensorSettings st;
  st.pixel.threshold_on = st.pixel.threshold_off = threshold;
  st.pixel.threshold_sigma = 0;
  st.pixel.refractory_us = 0;
  st.noise.rate_hz = 0;
  st.noise.hot_pixels = 0;
  return st;
}

inline std::vector<Event> run(const Scene& s, const SensorSettings& st, Micros duration_us, std::uint64_t seed = 1) {
  CollectSink sink;
  simulate(s, st, seed, duration_us, sink, 4096);
  return sink.events;
}

}  // namespace pltrack::sim::test
