// Camera motion: smooth 1-D curves (cubic Hermite splines through keys with
// given values and slopes) for each degree of freedom the image sees.
#pragma once

#include <vector>

#include "sim/vec2.hpp"

namespace pltrack::sim {

// Piecewise cubic Hermite curve through keys (time s, value, slope per s).
// Before the first key and after the last one the curve holds the end value
// (zero slope). Keys must have strictly increasing times.
class Curve {
 public:
  struct Key {
    double t = 0, value = 0, slope = 0;
  };
  Curve() = default;
  explicit Curve(double constant) { keys_.push_back({0.0, constant, 0.0}); }
  // Appends a key; throws std::invalid_argument if t does not increase.
  void add(double t, double value, double slope = 0.0);
  double value(double t) const;
  double slope(double t) const;
  const std::vector<Key>& keys() const { return keys_; }
  bool empty() const { return keys_.empty(); }

 private:
  std::size_t segment(double t) const;
  std::vector<Key> keys_;
};

// What the camera motion does to the image at one time.
struct Pose {
  Vec2 translation;  // px, image motion of a scene element at parallax 1 (moves it by -translation)
  double roll = 0;   // rad, rotation of the image about its centre
  Vec2 pan;          // px, image shift of everything alike (camera pan / tilt / yaw)
};

struct CameraMotion {
  Curve tx{0.0}, ty{0.0}, roll{0.0}, pan_x{0.0}, pan_y{0.0};
  Pose at(double t_s) const {
    return Pose{{tx.value(t_s), ty.value(t_s)}, roll.value(t_s), {pan_x.value(t_s), pan_y.value(t_s)}};
  }
};

// Image position at pose `pose` of a point that is at `rest` (image px) at the
// rest pose, for a scene element with the given parallax (1 / relative depth):
//   u = c + R(roll) (rest - c - parallax * translation) + pan.
inline Vec2 project_point(Vec2 rest, double parallax, const Pose& pose, Vec2 centre) {
  return centre + (rest - centre - pose.translation * parallax).rotated(pose.roll) + pose.pan;
}
// The inverse: the rest position of what is seen at image point u.
inline Vec2 unproject_point(Vec2 u, double parallax, const Pose& pose, Vec2 centre) {
  return centre + (u - pose.pan - centre).rotated(-pose.roll) + pose.translation * parallax;
}

}  // namespace pltrack::sim
