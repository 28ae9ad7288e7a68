// A minimal 2-D vector for image geometry (x right, y down, pixels).
#pragma once

#include <cmath>

namespace pltrack::sim {

struct Vec2 {
  double x = 0, y = 0;
  Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(double s) const { return {x * s, y * s}; }
  double dot(Vec2 o) const { return x * o.x + y * o.y; }
  double norm() const { return std::sqrt(x * x + y * y); }
  // Rotated by angle a (counter-clockwise in x-right/y-up terms, i.e. from +x towards +y).
  Vec2 rotated(double a) const {
    const double c = std::cos(a), s = std::sin(a);
    return {c * x - s * y, s * x + c * y};
  }
};

inline Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

// An undirected line angle folded into (-pi/2, pi/2] (the tracks' convention).
inline double fold_angle(double a) {
  a = std::fmod(a, M_PI);
  if (a <= -M_PI / 2) a += M_PI;
  if (a > M_PI / 2) a -= M_PI;
  return a;
}

// Angle between two undirected lines, in [0, pi/2].
inline double line_angle_diff(double a, double b) {
  double d = std::fabs(fold_angle(a - b));
  return d;
}

}  // namespace pltrack::sim
