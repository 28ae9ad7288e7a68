// Test streams and summaries shared by the backends' identity tests: a small
// generator of moving straight lines plus noise, and a flat reading of
// summary JSON.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/events.hpp"

namespace pltrack::test {

// Straight edges sweeping over the sensor (each a segment with its own
// direction, speed and length, appearing and disappearing), events along
// them with position jitter, plus uniform noise; times non-decreasing with
// repeated timestamps.
struct SynthOptions {
  SensorSize sensor{128, 96};
  Micros duration_us = 200000;
  int lines = 6;
  double edge_rate = 60;     // events per px of edge per second
  double noise_rate = 0.5;   // events per pixel per second
  Micros t0 = 1000000;
};

// The default options with `lines` lines over `duration_us`.
inline SynthOptions synth_options(int lines, Micros duration_us) {
  SynthOptions o;
  o.lines = lines;
  o.duration_us = duration_us;
  return o;
}

inline EventBatch synth_stream(std::uint64_t seed, const SynthOptions& o = {}) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  struct Seg {
    double cx, cy, dx, dy, vx, vy, half;
    Micros from, to;
  };
  std::vector<Seg> segs;
  const double W = o.sensor.width, H = o.sensor.height;
  for (int i = 0; i < o.lines; ++i) {
    const double a = U(rng) * std::numbers::pi;
    const double speed = (U(rng) < 0.2 ? 0.0 : 20 + 200 * U(rng)) / 1e6;  // px/us, some still
    const double n = a + std::numbers::pi / 2;
    Seg s{W * U(rng), H * U(rng), std::cos(a), std::sin(a), speed * std::cos(n), speed * std::sin(n),
          10 + 0.4 * std::max(W, H) * U(rng), static_cast<Micros>(U(rng) * o.duration_us * 0.5), 0};
    s.to = s.from + static_cast<Micros>((0.3 + 0.7 * U(rng)) * o.duration_us);
    segs.push_back(s);
  }
  struct Ev {
    Micros t;
    std::uint16_t x, y;
    std::uint8_t p;
  };
  std::vector<Ev> evs;
  const Micros step = 250;  // us per emission step
  for (Micros t = 0; t < o.duration_us; t += step) {
    for (const Seg& s : segs) {
      if (t < s.from || t >= s.to) continue;
      const double cx = s.cx + s.vx * (t - s.from), cy = s.cy + s.vy * (t - s.from);
      const double expected = o.edge_rate * 2 * s.half * (static_cast<double>(step) / 1e6);
      std::poisson_distribution<int> P(expected);
      const int k = P(rng);
      for (int q = 0; q < k; ++q) {
        const double u = (2 * U(rng) - 1) * s.half;
        const double jitter = (U(rng) - 0.5) * 1.2;
        const double x = cx + u * s.dx - jitter * s.dy, y = cy + u * s.dy + jitter * s.dx;
        if (x < 0 || y < 0 || x >= W || y >= H) continue;
        evs.push_back({o.t0 + t + static_cast<Micros>(U(rng) * step), static_cast<std::uint16_t>(x),
                       static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(U(rng) < 0.5)});
      }
    }
    std::poisson_distribution<int> N(o.noise_rate * W * H * (static_cast<double>(step) / 1e6));
    const int k = N(rng);
    for (int q = 0; q < k; ++q) {
      evs.push_back({o.t0 + t + static_cast<Micros>(U(rng) * step), static_cast<std::uint16_t>(U(rng) * W),
                     static_cast<std::uint16_t>(U(rng) * H), static_cast<std::uint8_t>(U(rng) < 0.5)});
    }
  }
  // Coarse time stamps (10 us) give many equal times.
  for (Ev& e : evs) e.t -= e.t % 10;
  std::stable_sort(evs.begin(), evs.end(), [](const Ev& a, const Ev& b) { return a.t < b.t; });
  EventBatch out;
  out.reserve(evs.size());
  for (const Ev& e : evs) out.push_back(Event{e.t, e.x, e.y, e.p});
  return out;
}

// The top-level members of a flat-ish JSON object (nested objects kept as
// their text): enough to compare summaries member by member.
inline std::map<std::string, std::string> json_members(const std::string& json) {
  std::map<std::string, std::string> out;
  std::size_t i = json.find('{');
  if (i == std::string::npos) return out;
  ++i;
  while (i < json.size()) {
    const std::size_t k0 = json.find('"', i);
    if (k0 == std::string::npos) break;
    const std::size_t k1 = json.find('"', k0 + 1);
    const std::string key = json.substr(k0 + 1, k1 - k0 - 1);
    std::size_t v = json.find(':', k1) + 1;
    while (v < json.size() && json[v] == ' ') ++v;
    std::size_t e = v;
    int depth = 0;
    bool in_string = false;
    for (; e < json.size(); ++e) {
      const char c = json[e];
      if (in_string) {
        if (c == '\\') ++e;
        else if (c == '"') in_string = false;
        continue;
      }
      if (c == '"') in_string = true;
      else if (c == '{' || c == '[') ++depth;
      else if (c == '}' || c == ']') {
        if (depth == 0) break;
        --depth;
      } else if (c == ',' && depth == 0) {
        break;
      }
    }
    out[key] = json.substr(v, e - v);
    i = e + 1;
  }
  return out;
}

}  // namespace pltrack::test
