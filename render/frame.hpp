// One frame: events of a time window (ON and OFF in two colours), true lines
// thin, tracked lines as segments in their state's colour with their IDs,
// and the time in the top-left corner. Sensor pixel (x, y) becomes the
// scale x scale block at (x * scale, y * scale).
#pragma once

#include <string>

#include "core/events.hpp"
#include "render/image.hpp"
#include "render/line_rows.hpp"

namespace pltrack::render {

Colour line_colour(LineKind kind);

class FrameBuilder {
 public:
  FrameBuilder(SensorSize sensor, int scale);

  // Starts a new frame: background only.
  void clear();
  // Later events overwrite earlier ones at the same pixel.
  void add_event(const Event& e);
  // Truth: 1 image px wide, no label. Tracks: scale + 1 image px wide (at least 2),
  // labelled with their ID (lines without an ID: no label).
  void add_line(const LineRow& line);
  // The time label, seconds with millisecond digits: "t = 12.345 s".
  void add_time(Micros since_start_us);

  const Image& image() const { return image_; }
  int scale() const { return scale_; }

 private:
  int font_scale() const;
  void draw_segment(double x0, double y0, double x1, double y1, int width, Colour c);

  SensorSize sensor_;
  int scale_;
  Image image_;
};

// "t = 12.345 s" (negative times keep their sign).
std::string time_label(Micros us);

}  // namespace pltrack::render
