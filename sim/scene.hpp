// A scene: thin dark lines (infinite or segments) in front of a sky and an
// optional textured background, seen by a moving camera. Everything is
// described in image pixels at the "rest" pose; the camera motion maps it
// to the image at any time (see motion.hpp).
#pragma once

#include <limits>
#include <memory>
#include <vector>

#include "core/events.hpp"
#include "sim/motion.hpp"
#include "sim/texture.hpp"

namespace pltrack::sim {

inline constexpr double kInfinite = std::numeric_limits<double>::infinity();

struct LineSpec {
  Vec2 point;                     // a point of the line (segment: its centre), rest pose, px
  double angle = 0;               // direction angle at the rest pose, rad (x right, y down)
  double half_length = kInfinite; // kInfinite: a line across the whole frame
  double width_px = 2.0;          // physical width in the image
  double contrast = 0.6;          // fraction of the background light it blocks (0..1)
  double parallax = 1.0;          // how strongly camera translation moves it (1 / relative depth)
};

// A line as seen at one time.
struct ImageLine {
  Vec2 p;              // point (segment centre)
  Vec2 d;              // unit direction
  Vec2 n;              // unit normal (-d.y, d.x)
  double half_length = kInfinite;
  bool infinite() const { return half_length == kInfinite; }
  double distance(Vec2 u) const { return n.dot(u - p); }  // signed
};

struct Background {
  // Sky: static (at infinity it does not move under translation); a
  // vertical log-intensity gradient plus faint static clouds.
  double sky_gradient = 0.3;   // log-intensity difference top to bottom
  double sky_clouds = 0.03;    // std of the cloud texture, log units
  double sky_cloud_px = 60.0;  // cloud feature size
  // Optional textured background (ground, trees) that moves with the camera,
  // in image rows >= texture_row, at the given parallax.
  std::shared_ptr<const Texture> texture;
  double texture_parallax = 0.5;
  int texture_row = 0;
  double texture_offset = 0.0;  // log-intensity offset of the texture relative to the sky
};

struct Scene {
  SensorSize sensor;
  std::vector<LineSpec> lines;
  CameraMotion motion;
  Background background;
  double psf_px = 1.0;  // width of the pixel footprint (box), px: 1 = ideal optics

  Vec2 centre() const { return {(sensor.width - 1) / 2.0, (sensor.height - 1) / 2.0}; }
  ImageLine line_at(std::size_t i, double t_s) const;
  ImageLine line_at(std::size_t i, const Pose& pose) const;
};

}  // namespace pltrack::sim
