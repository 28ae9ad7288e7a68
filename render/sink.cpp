#include "render/sink.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "render/sinks.hpp"

namespace pltrack::render {

namespace {

bool ends_with_ci(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.begin(), suffix.end(), s.end() - static_cast<long>(suffix.size()),
                    [](char want, char got) { return std::tolower(static_cast<unsigned char>(got)) == want; });
}

// Creates the folder an output file goes in, so "out/run1/video.mp4" works
// without a mkdir first.
void create_parent(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
}

}  // namespace

SinkKind sink_kind(const std::string& path) {
  if (ends_with_ci(path, ".mp4")) return SinkKind::Mp4;
  if (ends_with_ci(path, ".gif")) return SinkKind::Gif;
  if (ends_with_ci(path, ".png")) return SinkKind::Png;
  return SinkKind::PngFolder;
}

std::unique_ptr<FrameSink> open_sink(const std::string& path, double fps) {
  switch (sink_kind(path)) {
    case SinkKind::Mp4: create_parent(path); return make_mp4_sink(path, fps);
    case SinkKind::Gif: create_parent(path); return make_gif_sink(path, fps);
    case SinkKind::Png: create_parent(path); return make_png_file_sink(path);
    case SinkKind::PngFolder: return make_png_folder_sink(path);
  }
  return make_png_folder_sink(path);
}

}  // namespace pltrack::render
