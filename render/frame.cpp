#include "render/frame.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "render/font.hpp"

namespace pltrack::render {

Colour line_colour(LineKind kind) {
  switch (kind) {
    case LineKind::Active: return Colour::Active;
    case LineKind::Hibernated: return Colour::Hibernated;
    case LineKind::Initializing: return Colour::Initializing;
    case LineKind::Truth: return Colour::Truth;
  }
  return Colour::Text;
}

std::string time_label(Micros us) {
  const char* sign = us < 0 ? "-" : "";
  const unsigned long long a = static_cast<unsigned long long>(us < 0 ? -us : us);
  char buf[48];
  std::snprintf(buf, sizeof buf, "t = %s%llu.%03llu s", sign, a / 1000000, (a / 1000) % 1000);
  return buf;
}

namespace {

int checked_scale(int scale) {
  if (scale < 1 || scale > 16) throw std::invalid_argument("scale must be 1..16");
  return scale;
}

}  // namespace

FrameBuilder::FrameBuilder(SensorSize sensor, int scale)
    : sensor_(sensor), scale_(checked_scale(scale)), image_(sensor.width * scale_, sensor.height * scale_) {}

void FrameBuilder::clear() { image_.fill(Colour::Background); }

void FrameBuilder::add_event(const Event& e) {
  image_.fill_rect(e.x * scale_, e.y * scale_, scale_, scale_, e.p ? Colour::EventOn : Colour::EventOff);
}

// A square brush stepped along the segment every half image pixel: simple,
// gap-free at any angle, and exact enough for 1-3 px wide lines.
void FrameBuilder::draw_segment(double x0, double y0, double x1, double y1, int width, Colour c) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(len * 2)));
  const double half = (width - 1) / 2.0;
  for (int i = 0; i <= steps; ++i) {
    const double f = static_cast<double>(i) / steps;
    const int px = static_cast<int>(std::floor(x0 + (x1 - x0) * f - half));
    const int py = static_cast<int>(std::floor(y0 + (y1 - y0) * f - half));
    image_.fill_rect(px, py, width, width, c);
  }
}

void FrameBuilder::add_line(const LineRow& line) {
  const double s = scale_;
  // Sensor pixel centres are at integer coordinates; image block centres at (x + 0.5) * scale.
  const double cx = (line.x + 0.5) * s, cy = (line.y + 0.5) * s;
  const double h = line.length / 2 * s;
  const double dx = std::cos(line.theta) * h, dy = std::sin(line.theta) * h;
  const bool truth = line.kind == LineKind::Truth;
  const Colour c = line_colour(line.kind);
  draw_segment(cx - dx, cy - dy, cx + dx, cy + dy, truth ? 1 : std::max(2, scale_ + 1), c);
  if (truth || line.id < 0) return;
  // The ID beside the midpoint, on the side of the normal pointing up, its
  // box 2 sensor px clear of the line.
  const int font = font_scale();
  const std::string id = std::to_string(line.id);
  double nx = -std::sin(line.theta), ny = std::cos(line.theta);
  if (ny > 0) {
    nx = -nx;
    ny = -ny;
  }
  const int w = text_width(id, font), th = text_height(font);
  const double off = 2.0 * s + std::abs(nx) * w / 2.0 + std::abs(ny) * th / 2.0;
  const int tx = static_cast<int>(std::lround(cx + nx * off)) - w / 2;
  const int ty = static_cast<int>(std::lround(cy + ny * off)) - th / 2;
  draw_text(image_, tx, ty, id, c, font);
}

// Labels readable at every scale without covering the picture: 1 font
// pixel per image pixel at scale 1, then growing at half the rate.
int FrameBuilder::font_scale() const { return scale_ <= 1 ? 1 : (scale_ + 2) / 2; }

void FrameBuilder::add_time(Micros since_start_us) {
  const int font = font_scale();
  draw_text(image_, 3 * font, 3 * font, time_label(since_start_us), Colour::Text, font);
}

}  // namespace pltrack::render
