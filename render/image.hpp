// A frame as palette indices: every colour the renderer uses is one entry
// of a fixed palette, so tests can ask "is this pixel the active colour"
// exactly, PNG and GIF files stay small (8-bit palette), and the mp4 sink
// expands to RGB only at the pipe.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace pltrack::render {

enum class Colour : std::uint8_t {
  Background = 0,
  EventOn,       // ON events (brightness up)
  EventOff,      // OFF events
  Active,        // tracked line, ACTIVE (red, as in the paper's figures)
  Hibernated,    // tracked line, HIBERNATED (yellow)
  Initializing,  // line without ID yet (grey)
  Truth,         // ground truth (thin)
  Text,          // time label
  Count
};

struct Rgb {
  std::uint8_t r, g, b;
};

inline constexpr std::array<Rgb, static_cast<std::size_t>(Colour::Count)> kPalette = {{
    {16, 16, 20},     // Background: near black
    {70, 140, 255},   // EventOn: blue
    {40, 190, 110},   // EventOff: green
    {255, 40, 40},    // Active: red
    {255, 215, 0},    // Hibernated: yellow
    {150, 150, 150},  // Initializing: grey
    {230, 60, 230},   // Truth: magenta
    {255, 255, 255},  // Text: white
}};

inline Rgb rgb(Colour c) { return kPalette[static_cast<std::size_t>(c)]; }

class Image {
 public:
  Image(int width, int height, Colour fill = Colour::Background);

  int width() const { return width_; }
  int height() const { return height_; }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  Colour at(int x, int y) const { return static_cast<Colour>(pixels_[index(x, y)]); }
  // Writes inside the image; pixels outside are ignored (lines may leave it).
  void set(int x, int y, Colour c) {
    if (contains(x, y)) pixels_[index(x, y)] = static_cast<std::uint8_t>(c);
  }
  void fill(Colour c);
  void fill_rect(int x, int y, int w, int h, Colour c);

  // Row-major palette indices (what PNG and GIF write).
  const std::vector<std::uint8_t>& indices() const { return pixels_; }
  // Row-major RGB, 3 bytes per pixel (what ffmpeg reads as rgb24).
  void to_rgb(std::vector<std::uint8_t>& out) const;

 private:
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
  }
  int width_;
  int height_;
  std::vector<std::uint8_t> pixels_;
};

}  // namespace pltrack::render
