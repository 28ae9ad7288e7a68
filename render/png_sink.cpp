// PNG sinks (libpng): one file, or a folder of numbered files.
#include <png.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "io/file.hpp"
#include "render/sink.hpp"
#include "render/sinks.hpp"

namespace pltrack::render {
namespace {

void append_bytes(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), n);
}

void no_flush(png_structp) {}

// libpng's default error path is longjmp, which would skip C++ destructors;
// throwing instead unwinds through libpng's C frames, which the x86-64 ABI's
// unwind tables (on by default in Debian's build) allow. Writing a valid
// image from memory can only fail for lack of memory.
[[noreturn]] void png_fail(png_structp, png_const_charp msg) { throw std::runtime_error(std::string("libpng: ") + msg); }

struct PngWriteStruct {
  png_structp png = nullptr;
  png_infop info = nullptr;
  PngWriteStruct() {
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, png_fail, nullptr);
    if (!png) throw std::runtime_error("libpng: out of memory");
    info = png_create_info_struct(png);
    if (!info) {
      png_destroy_write_struct(&png, nullptr);
      throw std::runtime_error("libpng: out of memory");
    }
  }
  ~PngWriteStruct() { png_destroy_write_struct(&png, &info); }
  PngWriteStruct(const PngWriteStruct&) = delete;
  PngWriteStruct& operator=(const PngWriteStruct&) = delete;
};

class PngFileSink final : public FrameSink {
 public:
  explicit PngFileSink(std::string path) : path_(std::move(path)) {}
  void write(const Image& frame) override {
    if (!written_) io::write_file_atomic(path_, encode_png(frame));
    written_ = true;
  }
  bool wants_more() const override { return !written_; }
  void finish() override {
    if (!written_) throw std::runtime_error("no frame to write to " + path_ + " (is the time range inside the input?)");
  }

 private:
  std::string path_;
  bool written_ = false;
};

class PngFolderSink final : public FrameSink {
 public:
  explicit PngFolderSink(std::string dir) : dir_(std::move(dir)) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec || !std::filesystem::is_directory(dir_)) {
      throw std::runtime_error("cannot create the frame folder " + dir_ + (ec ? ": " + ec.message() : ""));
    }
  }
  void write(const Image& frame) override {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06llu.png", static_cast<unsigned long long>(count_++));
    io::write_file_atomic((std::filesystem::path(dir_) / name).string(), encode_png(frame));
  }
  void finish() override {}

 private:
  std::string dir_;
  unsigned long long count_ = 0;
};

}  // namespace

std::string encode_png(const Image& frame) {
  std::string out;
  PngWriteStruct s;
  png_set_write_fn(s.png, &out, append_bytes, no_flush);
  png_set_IHDR(s.png, s.info, static_cast<png_uint_32>(frame.width()), static_cast<png_uint_32>(frame.height()), 8,
               PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_color palette[kPalette.size()];
  for (std::size_t i = 0; i < kPalette.size(); ++i) palette[i] = {kPalette[i].r, kPalette[i].g, kPalette[i].b};
  png_set_PLTE(s.png, s.info, palette, static_cast<int>(kPalette.size()));
  png_write_info(s.png, s.info);
  const auto& px = frame.indices();
  for (int y = 0; y < frame.height(); ++y) {
    png_write_row(s.png, const_cast<png_bytep>(px.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(frame.width())));
  }
  png_write_end(s.png, nullptr);
  return out;
}

std::unique_ptr<FrameSink> make_png_file_sink(const std::string& path) { return std::make_unique<PngFileSink>(path); }
std::unique_ptr<FrameSink> make_png_folder_sink(const std::string& dir) { return std::make_unique<PngFolderSink>(dir); }

}  // namespace pltrack::render
