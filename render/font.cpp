#include "render/font.hpp"

#include <array>
#include <cstdint>

namespace pltrack::render {
namespace {

// Seven rows, five bits each (bit 4 = leftmost column).
using Glyph = std::array<std::uint8_t, kGlyphHeight>;

Glyph glyph(char c) {
  switch (c) {
    case '0': return {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E};
    case '1': return {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E};
    case '2': return {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F};
    case '3': return {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E};
    case '4': return {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02};
    case '5': return {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E};
    case '6': return {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E};
    case '7': return {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08};
    case '8': return {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E};
    case '9': return {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C};
    case '.': return {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C};
    case '-': return {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00};
    case ':': return {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00};
    case '=': return {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00};
    case ' ': return {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
    case 's': return {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E};
    case 't': return {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06};
    default: return {0x1F, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1F};
  }
}

bool lit(const Glyph& g, int col, int row) { return (g[static_cast<std::size_t>(row)] >> (kGlyphWidth - 1 - col)) & 1; }

void draw_glyph(Image& img, int x, int y, const Glyph& g, Colour colour, int scale) {
  for (int row = 0; row < kGlyphHeight; ++row) {
    for (int col = 0; col < kGlyphWidth; ++col) {
      if (lit(g, col, row)) img.fill_rect(x + col * scale, y + row * scale, scale, scale, colour);
    }
  }
}

}  // namespace

int text_width(std::string_view text, int scale) {
  if (text.empty()) return 0;
  return (static_cast<int>(text.size()) * kGlyphAdvance - 1) * scale;
}

void draw_text(Image& img, int x, int y, std::string_view text, Colour colour, int scale, bool shadow) {
  if (shadow) {
    int cx = x;
    for (const char c : text) {
      const Glyph g = glyph(c);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx != 0 || dy != 0) draw_glyph(img, cx + dx * scale, y + dy * scale, g, Colour::Background, scale);
        }
      }
      cx += kGlyphAdvance * scale;
    }
  }
  for (const char c : text) {
    draw_glyph(img, x, y, glyph(c), colour, scale);
    x += kGlyphAdvance * scale;
  }
}

}  // namespace pltrack::render
