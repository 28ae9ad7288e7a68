// The drawing primitives: clipping, the bitmap font, the time label, PNG bytes.
#include <gtest/gtest.h>

#include "render/font.hpp"
#include "render/frame.hpp"
#include "render/image.hpp"
#include "render/sink.hpp"
#include "tests/render/png_decode.hpp"

namespace pltrack::render {
namespace {

int count(const Image& img, Colour c) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) n += img.at(x, y) == c;
  }
  return n;
}

TEST(Image, FillRectClipsAtTheBorder) {
  Image img(10, 8);
  img.fill_rect(-3, -3, 5, 5, Colour::Active);  // 2 x 2 inside
  img.fill_rect(8, 6, 10, 10, Colour::Hibernated);  // 2 x 2 inside
  img.set(100, 100, Colour::Text);  // outside: ignored
  EXPECT_EQ(count(img, Colour::Active), 4);
  EXPECT_EQ(count(img, Colour::Hibernated), 4);
  EXPECT_EQ(count(img, Colour::Text), 0);
  EXPECT_EQ(img.at(0, 0), Colour::Active);
  EXPECT_EQ(img.at(9, 7), Colour::Hibernated);
  EXPECT_THROW(Image(0, 5), std::invalid_argument);
}

TEST(Font, DrawsInsideItsBoxAndDifferentDigitsDiffer) {
  Image a(40, 20), b(40, 20);
  draw_text(a, 2, 2, "12", Colour::Text, 1, false);
  draw_text(b, 2, 2, "17", Colour::Text, 1, false);
  EXPECT_GT(count(a, Colour::Text), 10);
  EXPECT_NE(a.indices(), b.indices());
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      const bool inside = x >= 2 && x < 2 + text_width("12", 1) && y >= 2 && y < 2 + text_height(1);
      if (!inside) {
        EXPECT_NE(a.at(x, y), Colour::Text) << x << "," << y;
      }
    }
  }
  EXPECT_EQ(text_width("12", 2), 2 * (2 * kGlyphAdvance - 1));
}

TEST(TimeLabel, SecondsWithMilliseconds) {
  EXPECT_EQ(time_label(0), "t = 0.000 s");
  EXPECT_EQ(time_label(12345678), "t = 12.345 s");
  EXPECT_EQ(time_label(-1500), "t = -0.001 s");
}

TEST(Png, EncodesThePaletteColoursAtTheirPlaces) {
  Image img(7, 5);
  img.set(3, 2, Colour::Active);
  img.set(6, 4, Colour::EventOn);
  const test::Decoded d = test::decode_png(encode_png(img));
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_EQ(d.width, 7);
  EXPECT_EQ(d.height, 5);
  EXPECT_TRUE(d.is(3, 2, Colour::Active));
  EXPECT_TRUE(d.is(6, 4, Colour::EventOn));
  EXPECT_TRUE(d.is(0, 0, Colour::Background));
}

TEST(Sink, KindFollowsTheExtension) {
  EXPECT_EQ(sink_kind("a/b.mp4"), SinkKind::Mp4);
  EXPECT_EQ(sink_kind("x.GIF"), SinkKind::Gif);
  EXPECT_EQ(sink_kind("f.png"), SinkKind::Png);
  EXPECT_EQ(sink_kind("frames"), SinkKind::PngFolder);
}

}  // namespace
}  // namespace pltrack::render
