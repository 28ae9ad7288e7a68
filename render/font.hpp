// A tiny built-in 5 x 7 bitmap font: just what frame labels need (digits,
// '.', '-', ':', '=', ' ', 's', 't'), so rendering needs no font library.
// Characters outside that set draw as a box, visibly wrong rather than silent.
#pragma once

#include <string_view>

#include "render/image.hpp"

namespace pltrack::render {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr int kGlyphAdvance = 6;  // glyph plus one column of space

// Size of `text` drawn with `scale` x `scale` pixels per font pixel.
int text_width(std::string_view text, int scale);
inline int text_height(int scale) { return kGlyphHeight * scale; }

// Draws `text` with its top-left corner at (x, y); with `shadow`, a
// background-coloured outline first so it reads over events.
void draw_text(Image& img, int x, int y, std::string_view text, Colour colour, int scale, bool shadow = true);

}  // namespace pltrack::render
