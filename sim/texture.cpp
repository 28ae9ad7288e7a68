#include "sim/texture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/coverage.hpp"
#include "sim/random.hpp"

namespace pltrack::sim {

namespace {

double lattice(std::uint64_t seed, std::uint64_t stream, std::int64_t ix, std::int64_t iy) {
  const std::uint64_t key = (static_cast<std::uint64_t>(ix) * 0x9E3779B1ULL) ^ (static_cast<std::uint64_t>(iy) << 32);
  return 2.0 * unit_double(hash_u64(seed, stream, key)) - 1.0;
}

double smooth(double s) { return s * s * (3 - 2 * s); }

}  // namespace

double value_noise(std::uint64_t seed, std::uint64_t stream, double x, double y, double period) {
  const double gx = x / period, gy = y / period;
  const double fx = std::floor(gx), fy = std::floor(gy);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double sx = smooth(gx - fx), sy = smooth(gy - fy);
  const double a = lattice(seed, stream, ix, iy), b = lattice(seed, stream, ix + 1, iy);
  const double c = lattice(seed, stream, ix, iy + 1), d = lattice(seed, stream, ix + 1, iy + 1);
  return (a * (1 - sx) + b * sx) * (1 - sy) + (c * (1 - sx) + d * sx) * sy;
}

Texture::Texture(const TextureSpec& spec, std::uint64_t seed) : size_(spec.size) {
  if (size_ < 16 || (size_ & (size_ - 1)) != 0) throw std::invalid_argument("texture size must be a power of two >= 16");
  const auto n = static_cast<std::size_t>(size_);
  v_.assign(n * n, 0.0f);
  // Octaves with periods that divide the size, so the texture wraps seamlessly.
  // (powers of two, the nearest to feature_px first).
  double period = std::exp2(std::round(std::log2(std::max(2.0, spec.feature_px))));
  period = std::min(period, static_cast<double>(size_));
  std::vector<double> acc(n * n, 0.0);
  double amp = 1.0;
  for (int o = 0; o < spec.octaves && period >= 2; ++o) {
    const auto cells = static_cast<std::int64_t>(size_ / static_cast<int>(period));
    for (std::size_t y = 0; y < n; ++y) {
      for (std::size_t x = 0; x < n; ++x) {
        const double gx = static_cast<double>(x) / period, gy = static_cast<double>(y) / period;
        const auto ix = static_cast<std::int64_t>(gx), iy = static_cast<std::int64_t>(gy);
        const double sx = smooth(gx - static_cast<double>(ix)), sy = smooth(gy - static_cast<double>(iy));
        const auto st = static_cast<std::uint64_t>(100 + o);
        const double a = lattice(seed, st, ix % cells, iy % cells), b = lattice(seed, st, (ix + 1) % cells, iy % cells);
        const double c = lattice(seed, st, ix % cells, (iy + 1) % cells);
        const double d = lattice(seed, st, (ix + 1) % cells, (iy + 1) % cells);
        acc[y * n + x] += amp * ((a * (1 - sx) + b * sx) * (1 - sy) + (c * (1 - sx) + d * sx) * sy);
      }
    }
    amp *= 0.5;
    period /= 2;
  }
  // Normalise to the requested standard deviation.
  double mean = 0, sq = 0;
  for (const double v : acc) mean += v;
  mean /= static_cast<double>(acc.size());
  for (const double v : acc) sq += (v - mean) * (v - mean);
  const double sd = std::sqrt(sq / static_cast<double>(acc.size()));
  const double scale = sd > 0 ? spec.contrast / sd : 0.0;
  for (std::size_t i = 0; i < acc.size(); ++i) v_[i] = static_cast<float>((acc[i] - mean) * scale);

  // Dark strokes, antialiased (pixel footprint 1 px), wrapping around.
  Rng rng(seed, Stream::Texture);
  const double h = 0.5;
  for (int s = 0; s < spec.strokes; ++s) {
    const double cx = rng.uniform(0, size_), cy = rng.uniform(0, size_);
    const double ang = rng.uniform(0, M_PI);
    const double half = 0.5 * rng.uniform(spec.stroke_min_px, spec.stroke_max_px);
    const double width = rng.uniform(1.0, 2.5);
    const double contrast = spec.stroke_contrast * rng.uniform(0.6, 1.0);
    const double dx = std::cos(ang), dy = std::sin(ang);
    const double ext = half + width;
    for (auto y = static_cast<std::int64_t>(std::floor(cy - ext)); y <= static_cast<std::int64_t>(std::ceil(cy + ext)); ++y) {
      for (auto x = static_cast<std::int64_t>(std::floor(cx - ext)); x <= static_cast<std::int64_t>(std::ceil(cx + ext));
           ++x) {
        const double rx = static_cast<double>(x) - cx, ry = static_cast<double>(y) - cy;
        const double along = rx * dx + ry * dy, across = -rx * dy + ry * dx;
        const double cov = box_overlap(across, width / 2, h) * box_overlap(along, half, h);
        if (cov <= 0) continue;
        const std::size_t i = static_cast<std::size_t>(y & (size_ - 1)) * n + static_cast<std::size_t>(x & (size_ - 1));
        v_[i] += static_cast<float>(std::log(1.0 - contrast * cov));
      }
    }
  }
}

}  // namespace pltrack::sim
