// Renders the scene's log intensity per pixel. Only pixels whose value can
// change are evaluated at each step: bands around the lines (at the start
// and end of the step) and the moving textured region.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/coverage.hpp"
#include "sim/scene.hpp"

namespace pltrack::sim {

class Renderer {
 public:
  explicit Renderer(const Scene& scene);

  // Log intensity of every pixel at time t (row-major, width * height).
  void render_all(double t_s, std::vector<double>& out);
  // Every pixel whose log intensity can differ between t0 and t1, each once,
  // in a deterministic order, with its log intensity at t1.
  void render_changes(double t0_s, double t1_s, std::vector<std::uint32_t>& pixels, std::vector<double>& values);
  // Upper bound of how far (px) anything visible moves in the image from t0 to t1.
  double max_displacement(double t0_s, double t1_s) const;

  // The coverage (0..1) of pixel centre u by a line (exposed for tests).
  double coverage(const ImageLine& l, const LineSpec& spec, Vec2 u) const;

 private:
  void stamp(std::uint32_t i, std::vector<std::uint32_t>& pixels);
  void accumulate_lines(const Pose& pose, bool only_stamped);
  // Image -> texture coordinates at one pose (affine): rest = M u + o.
  struct TextureMap {
    double m00 = 1, m01 = 0, m10 = 0, m11 = 1, ox = 0, oy = 0;
  };
  TextureMap texture_map(const Pose& pose) const;
  double background(std::uint32_t i, const TextureMap& map) const;

  const Scene& scene_;
  int width_, height_;
  std::vector<double> sky_;     // static sky, log intensity
  std::vector<double> trans_;   // product of line transmissions, per pixel
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;
  int texture_row_;             // first textured row (height: no texture)
};

}  // namespace pltrack::sim
