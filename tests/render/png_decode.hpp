// Decoding PNG files in tests with libpng's own reader (not the renderer's
// code), as RGB: what any viewer would see.
#pragma once

#include <png.h>

#include <cstdint>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace pltrack::render::test {

struct Decoded {
  bool ok = false;
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  std::string error;

  bool is(int x, int y, Colour c) const {
    const Rgb want = rgb_of(c);
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
    return rgb[i] == want.r && rgb[i + 1] == want.g && rgb[i + 2] == want.b;
  }
  static Rgb rgb_of(Colour c) { return kPalette[static_cast<std::size_t>(c)]; }
};

inline Decoded decode_png(const std::string& bytes) {
  Decoded d;
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size())) {
    d.error = img.message;
    return d;
  }
  img.format = PNG_FORMAT_RGB;
  d.width = static_cast<int>(img.width);
  d.height = static_cast<int>(img.height);
  d.rgb.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, d.rgb.data(), 0, nullptr)) {
    d.error = img.message;
    return d;
  }
  d.ok = true;
  return d;
}

}  // namespace pltrack::render::test
