#include "sim/noise.hpp"

#include <cmath>

namespace pltrack::sim {

NoiseSource::NoiseSource(SensorSize sensor, const NoiseModel& model, std::uint64_t seed) : sensor_(sensor) {
  const auto n = static_cast<std::uint64_t>(sensor.width) * static_cast<std::uint64_t>(sensor.height);
  if (model.rate_hz > 0) {
    Stream1 s{Rng(seed, Stream::Noise, 0), model.rate_hz * static_cast<double>(n) * 1e-6, 0.0, -1};
    advance(s);
    streams_.push_back(s);
  }
  if (model.hot_rate_hz > 0) {
    for (int k = 0; k < model.hot_pixels; ++k) {
      const auto pixel = static_cast<std::int64_t>(
          (static_cast<unsigned __int128>(hash_u64(seed, Stream::HotPixels, static_cast<std::uint64_t>(k))) * n) >> 64);
      Stream1 s{Rng(seed, Stream::HotPixels, 1000 + static_cast<std::uint64_t>(k)), model.hot_rate_hz * 1e-6, 0.0, pixel};
      advance(s);
      streams_.push_back(s);
    }
  }
}

void NoiseSource::advance(Stream1& s) { s.next_us += s.rng.exponential(s.rate_per_us); }

void NoiseSource::generate_until(Micros t_end, std::vector<Event>& out) {
  const auto n = static_cast<std::uint64_t>(sensor_.width) * static_cast<std::uint64_t>(sensor_.height);
  for (Stream1& s : streams_) {
    while (std::floor(s.next_us) < static_cast<double>(t_end)) {
      const auto t = static_cast<Micros>(std::floor(s.next_us));
      const std::uint64_t pixel = s.pixel >= 0 ? static_cast<std::uint64_t>(s.pixel) : s.rng.below(n);
      const auto p = static_cast<std::uint8_t>(s.rng.next_u64() >> 63);
      out.push_back(Event{t, static_cast<std::uint16_t>(pixel % static_cast<std::uint64_t>(sensor_.width)),
                          static_cast<std::uint16_t>(pixel / static_cast<std::uint64_t>(sensor_.width)), p});
      ++produced_;
      advance(s);
    }
  }
}

std::vector<std::uint32_t> NoiseSource::hot_pixels() const {
  std::vector<std::uint32_t> out;
  for (const Stream1& s : streams_) {
    if (s.pixel >= 0) out.push_back(static_cast<std::uint32_t>(s.pixel));
  }
  return out;
}

}  // namespace pltrack::sim
