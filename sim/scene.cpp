#include "sim/scene.hpp"

namespace pltrack::sim {

ImageLine Scene::line_at(std::size_t i, const Pose& pose) const {
  const LineSpec& s = lines[i];
  ImageLine l;
  l.p = project_point(s.point, s.parallax, pose, centre());
  l.d = unit(s.angle + pose.roll);
  l.n = Vec2{-l.d.y, l.d.x};
  l.half_length = s.half_length;
  return l;
}

ImageLine Scene::line_at(std::size_t i, double t_s) const { return line_at(i, motion.at(t_s)); }

}  // namespace pltrack::sim
