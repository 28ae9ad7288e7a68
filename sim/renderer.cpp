#include "sim/renderer.hpp"

#include <algorithm>
#include <cmath>

#include "sim/texture.hpp"

namespace pltrack::sim {

namespace {

// Calls f(pixel index) for every pixel centre within distance r of line a or
// of line b (the hull of both bands, column by column), limited to the
// segments' extents (plus r and end_pad) for finite lines. a and b are the
// same line at the start and the end of a step.
template <class F>
void for_band(const ImageLine& a, const ImageLine& b, double r, double end_pad, int width, int height, F&& f) {
  const bool by_column = std::fabs(a.d.x) >= std::fabs(a.d.y);
  auto U = [&](Vec2 p) { return by_column ? p.x : p.y; };
  auto V = [&](Vec2 p) { return by_column ? p.y : p.x; };
  const int nu = by_column ? width : height, nv = by_column ? height : width;
  double ulo = 0, uhi = nu - 1, vlo = 0, vhi = nv - 1;
  if (!a.infinite()) {
    ulo = vlo = 1e300;
    uhi = vhi = -1e300;
    for (const ImageLine* l : {&a, &b}) {
      for (const double s : {-1.0, 1.0}) {
        const Vec2 e = l->p + l->d * (s * (l->half_length + end_pad));
        ulo = std::min(ulo, U(e) - r);
        uhi = std::max(uhi, U(e) + r);
        vlo = std::min(vlo, V(e) - r);
        vhi = std::max(vhi, V(e) + r);
      }
    }
  }
  const int u0 = std::max(0, static_cast<int>(std::ceil(ulo)));
  const int u1 = std::min(nu - 1, static_cast<int>(std::floor(uhi)));
  // Each line: nu_ * u + nv_ * v = c.
  const double nua = U(a.n), nva = V(a.n), ca = a.n.dot(a.p);
  const double nub = U(b.n), nvb = V(b.n), cb = b.n.dot(b.p);
  const double ha = r / std::fabs(nva), hb = r / std::fabs(nvb);
  for (int u = u0; u <= u1; ++u) {
    const double va = (ca - nua * u) / nva, vb = (cb - nub * u) / nvb;
    double lo = std::min(va - ha, vb - hb), hi = std::max(va + ha, vb + hb);
    lo = std::max(lo, vlo);
    hi = std::min(hi, vhi);
    const int v0 = std::max(0, static_cast<int>(std::ceil(lo)));
    const int v1 = std::min(nv - 1, static_cast<int>(std::floor(hi)));
    for (int v = v0; v <= v1; ++v) {
      f(by_column ? static_cast<std::uint32_t>(v) * static_cast<std::uint32_t>(width) + static_cast<std::uint32_t>(u)
                  : static_cast<std::uint32_t>(u) * static_cast<std::uint32_t>(width) + static_cast<std::uint32_t>(v));
    }
  }
}

double support_radius(const LineSpec& s, double psf) { return s.width_px / 2 + psf / 2; }

}  // namespace

Renderer::Renderer(const Scene& scene)
    : scene_(scene), width_(scene.sensor.width), height_(scene.sensor.height) {
  const auto n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  sky_.resize(n);
  trans_.assign(n, 1.0);
  stamp_.assign(n, 0);
  const Background& bg = scene.background;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      // Brighter at the top; clouds as two octaves of value noise.
      const double g = height_ > 1 ? static_cast<double>(y) / (height_ - 1) - 0.5 : 0.0;
      double clouds = 0;
      if (bg.sky_clouds > 0) {
        clouds = 0.8 * value_noise(0x5CA1AB1E, 1, x, y, bg.sky_cloud_px) +
                 0.4 * value_noise(0x5CA1AB1E, 2, x, y, bg.sky_cloud_px / 2);
        clouds *= bg.sky_clouds / 0.36;  // that sum has a standard deviation of about 0.36
      }
      sky_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)] =
          -bg.sky_gradient * g + clouds;
    }
  }
  texture_row_ = bg.texture ? std::clamp(bg.texture_row, 0, height_) : height_;
}

double Renderer::coverage(const ImageLine& l, const LineSpec& spec, Vec2 u) const {
  const double h = scene_.psf_px / 2;
  double c = box_overlap(std::fabs(l.distance(u)), spec.width_px / 2, h);
  if (c > 0 && !l.infinite()) c *= box_overlap(l.d.dot(u - l.p), l.half_length, h);
  return c;
}

Renderer::TextureMap Renderer::texture_map(const Pose& pose) const {
  // unproject_point: rest = c + R(-roll) (u - pan - c) + parallax * translation.
  const Background& bg = scene_.background;
  const Vec2 c = scene_.centre();
  TextureMap m;
  const double cs = std::cos(-pose.roll), sn = std::sin(-pose.roll);
  m.m00 = cs;
  m.m01 = -sn;
  m.m10 = sn;
  m.m11 = cs;
  const Vec2 shift = pose.pan + c;
  m.ox = c.x - (m.m00 * shift.x + m.m01 * shift.y) + bg.texture_parallax * pose.translation.x;
  m.oy = c.y - (m.m10 * shift.x + m.m11 * shift.y) + bg.texture_parallax * pose.translation.y;
  return m;
}

double Renderer::background(std::uint32_t i, const TextureMap& m) const {
  const auto w = static_cast<std::uint32_t>(width_);
  const int y = static_cast<int>(i / w);
  if (y < texture_row_) return sky_[i];
  const double fx = static_cast<double>(i % w), fy = static_cast<double>(y);
  return scene_.background.texture->sample(m.m00 * fx + m.m01 * fy + m.ox, m.m10 * fx + m.m11 * fy + m.oy) +
         scene_.background.texture_offset;
}

void Renderer::stamp(std::uint32_t i, std::vector<std::uint32_t>& pixels) {
  if (stamp_[i] == epoch_) return;
  stamp_[i] = epoch_;
  trans_[i] = 1.0;
  pixels.push_back(i);
}

void Renderer::accumulate_lines(const Pose& pose, bool only_stamped) {
  const double h = scene_.psf_px / 2;
  for (std::size_t k = 0; k < scene_.lines.size(); ++k) {
    const LineSpec& spec = scene_.lines[k];
    if (spec.contrast <= 0) continue;
    const ImageLine l = scene_.line_at(k, pose);
    for_band(l, l, support_radius(spec, scene_.psf_px), h, width_, height_, [&](std::uint32_t i) {
      if (only_stamped && stamp_[i] != epoch_) return;
      const Vec2 u{static_cast<double>(i % static_cast<std::uint32_t>(width_)),
                   static_cast<double>(i / static_cast<std::uint32_t>(width_))};
      const double c = coverage(l, spec, u);
      if (c > 0) trans_[i] *= 1.0 - spec.contrast * c;
    });
  }
}

void Renderer::render_all(double t_s, std::vector<double>& out) {
  const Pose pose = scene_.motion.at(t_s);
  std::fill(trans_.begin(), trans_.end(), 1.0);
  accumulate_lines(pose, false);
  out.resize(trans_.size());
  const TextureMap map = texture_map(pose);
  for (std::uint32_t i = 0; i < out.size(); ++i) out[i] = background(i, map) + (trans_[i] < 1.0 ? std::log(trans_[i]) : 0.0);
  std::fill(trans_.begin(), trans_.end(), 1.0);
}

void Renderer::render_changes(double t0_s, double t1_s, std::vector<std::uint32_t>& pixels, std::vector<double>& values) {
  pixels.clear();
  values.clear();
  if (++epoch_ == 0) {  // wrapped: restart the stamps
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
  const Pose p0 = scene_.motion.at(t0_s), p1 = scene_.motion.at(t1_s);
  if (texture_row_ < height_) {
    const auto first = static_cast<std::uint32_t>(texture_row_) * static_cast<std::uint32_t>(width_);
    const auto end = static_cast<std::uint32_t>(height_) * static_cast<std::uint32_t>(width_);
    for (std::uint32_t i = first; i < end; ++i) stamp(i, pixels);
  }
  const double h = scene_.psf_px / 2;
  for (std::size_t k = 0; k < scene_.lines.size(); ++k) {
    const LineSpec& spec = scene_.lines[k];
    if (spec.contrast <= 0) continue;
    for_band(scene_.line_at(k, p0), scene_.line_at(k, p1), support_radius(spec, scene_.psf_px), h, width_, height_,
             [&](std::uint32_t i) { stamp(i, pixels); });
  }
  accumulate_lines(p1, true);
  values.resize(pixels.size());
  const TextureMap map = texture_map(p1);
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const std::uint32_t i = pixels[k];
    values[k] = background(i, map) + (trans_[i] < 1.0 ? std::log(trans_[i]) : 0.0);
  }
}

double Renderer::max_displacement(double t0_s, double t1_s) const {
  const Pose p0 = scene_.motion.at(t0_s), p1 = scene_.motion.at(t1_s);
  const Vec2 corners[4] = {{0, 0},
                           {static_cast<double>(width_ - 1), 0},
                           {0, static_cast<double>(height_ - 1)},
                           {static_cast<double>(width_ - 1), static_cast<double>(height_ - 1)}};
  double m = 0;
  for (std::size_t k = 0; k < scene_.lines.size(); ++k) {
    const ImageLine a = scene_.line_at(k, p0), b = scene_.line_at(k, p1);
    if (a.infinite()) {
      // Perpendicular motion is linear along the line: largest at a corner.
      for (const Vec2& c : corners) m = std::max(m, std::fabs(b.distance(c) - a.distance(c)));
    } else {
      for (const double s : {-1.0, 1.0}) {
        m = std::max(m, ((b.p + b.d * (s * b.half_length)) - (a.p + a.d * (s * a.half_length))).norm());
      }
    }
  }
  if (texture_row_ < height_) {
    const Background& bg = scene_.background;
    for (const Vec2& c : corners) {
      const Vec2 rest = unproject_point(c, bg.texture_parallax, p0, scene_.centre());
      m = std::max(m, (project_point(rest, bg.texture_parallax, p1, scene_.centre()) - c).norm());
    }
  }
  return m;
}

}  // namespace pltrack::sim
