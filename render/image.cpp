#include "render/image.hpp"

#include <algorithm>
#include <stdexcept>

namespace pltrack::render {

Image::Image(int width, int height, Colour fill_colour) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("image size must be positive");
  pixels_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height),
                 static_cast<std::uint8_t>(fill_colour));
}

void Image::fill(Colour c) { std::fill(pixels_.begin(), pixels_.end(), static_cast<std::uint8_t>(c)); }

void Image::fill_rect(int x, int y, int w, int h, Colour c) {
  const int x0 = std::max(x, 0), y0 = std::max(y, 0);
  const int x1 = std::min(x + w, width_), y1 = std::min(y + h, height_);
  for (int yy = y0; yy < y1; ++yy) {
    std::fill_n(pixels_.begin() + static_cast<long>(index(x0, yy)), std::max(0, x1 - x0), static_cast<std::uint8_t>(c));
  }
}

void Image::to_rgb(std::vector<std::uint8_t>& out) const {
  out.resize(pixels_.size() * 3);
  std::uint8_t* o = out.data();
  for (const std::uint8_t i : pixels_) {
    const Rgb& c = kPalette[i];
    *o++ = c.r;
    *o++ = c.g;
    *o++ = c.b;
  }
}

}  // namespace pltrack::render
