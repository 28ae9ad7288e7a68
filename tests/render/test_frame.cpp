// One frame: events in their polarity's colour, lines in their state's
// colour along their segment and nowhere else, the ID beside them.
#include <gtest/gtest.h>

#include <cmath>

#include "render/frame.hpp"

namespace pltrack::render {
namespace {

// Distance of image pixel (u, v)'s centre to the segment of a line, in image px.
double distance_to(const LineRow& l, int scale, int u, int v) {
  const double px = (u + 0.5) / scale - 0.5, py = (v + 0.5) / scale - 0.5;  // sensor coordinates
  const double dx = std::cos(l.theta), dy = std::sin(l.theta);
  const double along = std::clamp((px - l.x) * dx + (py - l.y) * dy, -l.length / 2, l.length / 2);
  return std::hypot(px - (l.x + along * dx), py - (l.y + along * dy)) * scale;
}

int count(const Image& img, Colour c) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) n += img.at(x, y) == c;
  }
  return n;
}

LineRow line(LineKind kind, std::int64_t id, double x, double y, double theta, double length) {
  LineRow r;
  r.kind = kind;
  r.id = id;
  r.x = x;
  r.y = y;
  r.theta = theta;
  r.length = length;
  return r;
}

TEST(Frame, EventsTakeTheirPolarityColour) {
  FrameBuilder f({100, 80}, 2);
  f.clear();
  f.add_event({0, 10, 10, 1});
  f.add_event({0, 20, 30, 0});
  EXPECT_EQ(f.image().width(), 200);
  EXPECT_EQ(f.image().height(), 160);
  EXPECT_EQ(f.image().at(20, 20), Colour::EventOn);
  EXPECT_EQ(f.image().at(21, 21), Colour::EventOn);
  EXPECT_EQ(f.image().at(40, 60), Colour::EventOff);
  EXPECT_EQ(count(f.image(), Colour::EventOn), 4);
  EXPECT_EQ(count(f.image(), Colour::Active), 0);  // no tracks: no line colour
  f.clear();
  EXPECT_EQ(count(f.image(), Colour::EventOn), 0);
}

TEST(Frame, ActiveLineIsRedAlongItsSegmentAndNowhereElse) {
  const int scale = 2;
  FrameBuilder f({120, 90}, scale);
  f.clear();
  const LineRow l = line(LineKind::Active, 7, 60, 45, 0.4, 50);
  f.add_line(l);
  const Image& img = f.image();
  // Along the segment: every sample point is red.
  for (double s = -l.length / 2 + 1; s <= l.length / 2 - 1; s += 1.0) {
    const int u = static_cast<int>((l.x + s * std::cos(l.theta) + 0.5) * scale);
    const int v = static_cast<int>((l.y + s * std::sin(l.theta) + 0.5) * scale);
    EXPECT_EQ(img.at(u, v), Colour::Active) << "s = " << s;
  }
  // Far from it (beyond the ID label's place): none.
  int far = 0;
  for (int v = 0; v < img.height(); ++v) {
    for (int u = 0; u < img.width(); ++u) far += img.at(u, v) == Colour::Active && distance_to(l, scale, u, v) > 24;
  }
  EXPECT_EQ(far, 0);
}

TEST(Frame, StatesHaveTheirColoursAndIdsAreDrawn) {
  FrameBuilder a({120, 90}, 2), b({120, 90}, 2);
  a.clear();
  b.clear();
  a.add_line(line(LineKind::Hibernated, 3, 60, 45, 0, 40));
  b.add_line(line(LineKind::Hibernated, 8, 60, 45, 0, 40));
  EXPECT_GT(count(a.image(), Colour::Hibernated), 80);
  EXPECT_EQ(count(a.image(), Colour::Active), 0);
  EXPECT_NE(a.image().indices(), b.image().indices());  // only the ID differs

  FrameBuilder c({120, 90}, 2);
  c.clear();
  c.add_line(line(LineKind::Initializing, -1, 60, 45, 0, 40));
  EXPECT_GT(count(c.image(), Colour::Initializing), 80);
  FrameBuilder t({120, 90}, 2);
  t.clear();
  t.add_line(line(LineKind::Truth, 0, 60, 45, 0, 40));
  // Truth is one image pixel wide: about the segment's length in image pixels.
  EXPECT_NEAR(count(t.image(), Colour::Truth), 80, 3);
}

TEST(Frame, TimeLabelIsWrittenInTheTopLeftCorner) {
  FrameBuilder f({120, 90}, 2);
  f.clear();
  f.add_time(1234000);
  int text = 0, outside = 0;
  for (int v = 0; v < f.image().height(); ++v) {
    for (int u = 0; u < f.image().width(); ++u) {
      if (f.image().at(u, v) != Colour::Text) continue;
      ++text;
      outside += u >= 140 || v >= 24;  // 11 glyphs at 2 px per font pixel, 6 px in from the corner
    }
  }
  EXPECT_GT(text, 30);
  EXPECT_EQ(outside, 0);
  EXPECT_THROW(FrameBuilder({10, 10}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace pltrack::render
