// Deterministic random numbers for the simulator: splitmix64 only, so the
// same seed gives the same numbers with every compiler and standard library
// (std:: distributions are implementation-defined and are never used).
#pragma once

#include <cmath>
#include <cstdint>

namespace pltrack::sim {

inline constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Counter-based: one independent number per (seed, stream, index), e.g. the
// threshold of pixel `index`, without any sequential state.
inline constexpr std::uint64_t hash_u64(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  std::uint64_t z = splitmix64_mix(seed + 0x9E3779B97F4A7C15ULL);
  z = splitmix64_mix(z ^ (stream * 0xD1B54A32D192ED03ULL + 0x8CB92BA72F3D8DD7ULL));
  return splitmix64_mix(z ^ (index + 0x9E3779B97F4A7C15ULL));
}

// [0, 1) with 53 random bits.
inline constexpr double unit_double(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

// Streams: every use of randomness has its own, so changing one part of
// the simulator (e.g. the noise) leaves the others' numbers unchanged.
enum class Stream : std::uint64_t {
  Scene = 1,
  ThresholdOn = 2,
  ThresholdOff = 3,
  InitialLevel = 4,
  Noise = 5,
  HotPixels = 6,
  Texture = 7,
  Sky = 8,
};

inline std::uint64_t hash_u64(std::uint64_t seed, Stream s, std::uint64_t index) {
  return hash_u64(seed, static_cast<std::uint64_t>(s), index);
}

// Sequential generator (splitmix64), for things drawn in order.
class Rng {
 public:
  Rng(std::uint64_t seed, Stream stream, std::uint64_t index = 0) : state_(hash_u64(seed, stream, index)) {}

  std::uint64_t next_u64() {
    state_ += 0x9E3779B97F4A7C15ULL;
    return splitmix64_mix(state_);
  }
  double uniform() { return unit_double(next_u64()); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Integer in [0, n), n > 0 (multiply-shift; bias below 2^-40 for n < 2^24).
  std::uint64_t below(std::uint64_t n) {
    return static_cast<std::uint64_t>((static_cast<unsigned __int128>(next_u64()) * n) >> 64);
  }
  // Standard normal, Box-Muller (one value per call: no hidden cache).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  // Exponential with the given rate (> 0).
  double exponential(double rate) { return -std::log(1.0 - uniform()) / rate; }

 private:
  std::uint64_t state_;
};

// Standard normal from a counter (for per-pixel values).
inline double normal_from(std::uint64_t seed, Stream s, std::uint64_t index) {
  const double u1 = 1.0 - unit_double(hash_u64(seed, s, 2 * index));
  const double u2 = unit_double(hash_u64(seed, s, 2 * index + 1));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace pltrack::sim
