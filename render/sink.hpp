// Where frames go. The output's name picks the sink: ".mp4" (ffmpeg, raw
// frames through a pipe), ".gif" (giflib, the fixed palette), ".png" (one
// frame: the first), anything else a folder of PNGs frame_000000.png, ...
// Every sink streams: it holds at most one frame.
#pragma once

#include <memory>
#include <string>

#include "render/image.hpp"

namespace pltrack::render {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void write(const Image& frame) = 0;
  // False once the sink takes no more frames (a single PNG).
  virtual bool wants_more() const { return true; }
  // Completes the output (files renamed into place, encoder closed).
  // Without finish(), a sink leaves no partial file at its path.
  virtual void finish() = 0;
};

enum class SinkKind { Mp4, Gif, Png, PngFolder };

SinkKind sink_kind(const std::string& path);

// Throws std::runtime_error if the output cannot be created.
std::unique_ptr<FrameSink> open_sink(const std::string& path, double fps);

// PNG bytes of a frame, 8-bit palette (what the PNG sinks write).
std::string encode_png(const Image& frame);

}  // namespace pltrack::render
