// Animated GIF (giflib): the fixed palette is the GIF's global colour map,
// so frames go in as they are, without quantisation, one at a time.
#include <gif_lib.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/file.hpp"
#include "render/sinks.hpp"

namespace pltrack::render {
namespace {

int write_to_file(GifFileType* gif, const GifByteType* data, int n) {
  static_cast<io::AtomicOutputFile*>(gif->UserData)->write(data, static_cast<std::size_t>(n));
  return n;
}

class GifSink final : public FrameSink {
 public:
  GifSink(const std::string& path, double fps) : file_(path), frame_cs_(100.0 / fps) {}
  ~GifSink() override {
    if (gif_) EGifCloseFile(gif_, nullptr);
  }
  GifSink(const GifSink&) = delete;
  GifSink& operator=(const GifSink&) = delete;

  void write(const Image& frame) override {
    if (!gif_) open(frame.width(), frame.height());
    if (frame.width() != width_ || frame.height() != height_) throw std::runtime_error("GIF frames must keep one size");
    // GIF delays are whole centiseconds: carry the rounding so the average rate is exact.
    due_cs_ += frame_cs_;
    const int delay = static_cast<int>(std::lround(due_cs_ - shown_cs_));
    shown_cs_ += delay;
    GraphicsControlBlock gcb{};
    gcb.DisposalMode = DISPOSAL_UNSPECIFIED;
    gcb.DelayTime = delay;
    gcb.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType ext[4];
    EGifGCBToExtension(&gcb, ext);
    check(EGifPutExtension(gif_, GRAPHICS_EXT_FUNC_CODE, 4, ext));
    check(EGifPutImageDesc(gif_, 0, 0, width_, height_, false, nullptr));
    row_.resize(static_cast<std::size_t>(width_));
    const auto& px = frame.indices();
    for (int y = 0; y < height_; ++y) {
      std::copy_n(px.begin() + static_cast<long>(y) * width_, width_, row_.begin());
      check(EGifPutLine(gif_, row_.data(), width_));
    }
  }

  void finish() override {
    if (!gif_) throw std::runtime_error("no frame to write to " + file_.path() + " (is the time range inside the input?)");
    int err = 0;
    const int ok = EGifCloseFile(gif_, &err);
    gif_ = nullptr;
    if (ok != GIF_OK) throw std::runtime_error(std::string("giflib: ") + GifErrorString(err));
    file_.commit();
  }

 private:
  void check(int rc) {
    if (rc != GIF_OK) throw std::runtime_error(std::string("giflib: ") + GifErrorString(gif_->Error));
  }

  void open(int width, int height) {
    width_ = width;
    height_ = height;
    int err = 0;
    gif_ = EGifOpen(&file_, write_to_file, &err);
    if (!gif_) throw std::runtime_error(std::string("giflib: ") + GifErrorString(err));
    EGifSetGifVersion(gif_, true);  // GIF89a: delays and looping
    GifColorType colours[8] = {};  // a colour map has 2^n entries: the palette padded to 8
    static_assert(kPalette.size() <= 8);
    for (std::size_t i = 0; i < kPalette.size(); ++i) colours[i] = {kPalette[i].r, kPalette[i].g, kPalette[i].b};
    ColorMapObject* map = GifMakeMapObject(8, colours);
    if (!map) throw std::runtime_error("giflib: out of memory");
    const int rc = EGifPutScreenDesc(gif_, width, height, 8, 0, map);
    GifFreeMapObject(map);
    check(rc);
    // NETSCAPE2.0 application block: loop forever.
    static const GifByteType kApp[] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
    static const GifByteType kLoop[] = {1, 0, 0};
    check(EGifPutExtensionLeader(gif_, APPLICATION_EXT_FUNC_CODE));
    check(EGifPutExtensionBlock(gif_, sizeof kApp, kApp));
    check(EGifPutExtensionBlock(gif_, sizeof kLoop, kLoop));
    check(EGifPutExtensionTrailer(gif_));
  }

  io::AtomicOutputFile file_;
  double frame_cs_;
  double due_cs_ = 0;
  double shown_cs_ = 0;
  GifFileType* gif_ = nullptr;
  int width_ = 0, height_ = 0;
  std::vector<GifPixelType> row_;
};

}  // namespace

std::unique_ptr<FrameSink> make_gif_sink(const std::string& path, double fps) {
  return std::make_unique<GifSink>(path, fps);
}

}  // namespace pltrack::render
