// The concrete sinks behind open_sink (render/sink.hpp), one file each.
#pragma once

#include <memory>
#include <string>

#include "render/sink.hpp"

namespace pltrack::render {

std::unique_ptr<FrameSink> make_png_file_sink(const std::string& path);
std::unique_ptr<FrameSink> make_png_folder_sink(const std::string& dir);
std::unique_ptr<FrameSink> make_gif_sink(const std::string& path, double fps);
std::unique_ptr<FrameSink> make_mp4_sink(const std::string& path, double fps);

}  // namespace pltrack::render
