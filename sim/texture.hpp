// Procedural textures in log intensity: multi-octave value noise with dark
// strokes (twigs, edges) for textured backgrounds, and the static sky.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace pltrack::sim {

struct TextureSpec {
  int size = 1024;              // side, px (power of two; the texture wraps)
  double feature_px = 16.0;     // lattice spacing of the coarsest octave
  int octaves = 4;
  double contrast = 0.3;        // standard deviation of the noise, log units
  int strokes = 300;            // dark strokes (twigs, cables, edges) on top
  double stroke_min_px = 6.0;
  double stroke_max_px = 30.0;
  double stroke_contrast = 0.5; // fraction of light a stroke blocks
};

class Texture {
 public:
  Texture() = default;
  Texture(const TextureSpec& spec, std::uint64_t seed);
  // Bilinear sample at texture coordinates (px), wrapping around.
  float sample(double x, double y) const {
    const double fx = x - std::floor(x), fy = y - std::floor(y);
    const auto ix = static_cast<std::int64_t>(std::floor(x)), iy = static_cast<std::int64_t>(std::floor(y));
    const std::int64_t m = size_ - 1;
    const std::size_t x0 = static_cast<std::size_t>(ix & m), x1 = static_cast<std::size_t>((ix + 1) & m);
    const std::size_t y0 = static_cast<std::size_t>(iy & m), y1 = static_cast<std::size_t>((iy + 1) & m);
    const std::size_t s = static_cast<std::size_t>(size_);
    const double a = v_[y0 * s + x0], b = v_[y0 * s + x1], c = v_[y1 * s + x0], d = v_[y1 * s + x1];
    return static_cast<float>((a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy);
  }
  int size() const { return size_; }

 private:
  int size_ = 0;
  std::vector<float> v_;
};

// Smooth value noise in [-1, 1] (one octave), lattice spacing `period` px.
double value_noise(std::uint64_t seed, std::uint64_t stream, double x, double y, double period);

}  // namespace pltrack::sim
