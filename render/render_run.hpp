// One rendering run: events file (+ tracks, + truth) -> frames -> a sink.
// What `pltrack render` does, callable from C++ (tests).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "io/reader.hpp"

namespace pltrack::render {

struct RenderOptions {
  std::string input;
  io::ReaderOptions reader;
  std::string tracks_path;  // empty: no tracked lines
  std::string truth_path;   // empty: no true lines
  std::string out_path;     // .mp4, .gif, .png (one frame) or a folder
  double fps = 30;          // frames per second of event time
  double window_ms = 20;    // events accumulated per frame
  // Seconds from the stream's first event (so recordings with absolute
  // Unix times read the same). from: the first frame's time (default: one
  // window in); to: the last frame's time at most (default: the stream's end).
  std::optional<double> from_s;
  std::optional<double> to_s;
  int scale = 2;                  // image pixels per sensor pixel
  double track_hold_ms = 20;      // a tracks row is shown this long (the tracker's check interval)
  // Called after every frame with the events read so far and the fraction
  // of the frames done (negative when the end is not known: no --to).
  std::function<void(std::uint64_t events, double fraction)> progress;
};

struct RenderResult {
  std::uint64_t frames = 0;
  int width = 0, height = 0;
};

// Throws std::invalid_argument for bad options, io::InputError for bad
// input, std::runtime_error for output failures.
RenderResult render_file(const RenderOptions& options);

}  // namespace pltrack::render
