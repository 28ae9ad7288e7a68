// H.264 mp4 through ffmpeg: raw RGB frames go down a pipe, so nothing but
// one frame is ever held here. ffmpeg writes a temporary file that finish()
// renames onto the target, like every other output of pltrack.
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

#include "io/file.hpp"
#include "render/sinks.hpp"

namespace pltrack::render {
namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class Mp4Sink final : public FrameSink {
 public:
  Mp4Sink(std::string path, double fps)
      : path_(std::move(path)), tmp_(io::temporary_path(path_)), fps_(fps) {
    // The temporary file renamed onto a device would replace the device (io::is_special_file).
    if (io::is_special_file(path_)) throw std::runtime_error(path_ + ": a video cannot be written to a device or pipe");
    // ffmpeg writes by name: a named temporary, and those of killed runs go first.
    io::remove_stale_temporaries(path_);
  }
  ~Mp4Sink() override {
    if (pipe_) {
      pclose(pipe_);
      std::error_code ec;
      std::filesystem::remove(tmp_, ec);
    }
  }
  Mp4Sink(const Mp4Sink&) = delete;
  Mp4Sink& operator=(const Mp4Sink&) = delete;

  void write(const Image& frame) override {
    if (!pipe_) start(frame.width(), frame.height());
    if (frame.width() != width_ || frame.height() != height_) throw std::runtime_error("video frames must keep one size");
    frame.to_rgb(rgb_);
    if (std::fwrite(rgb_.data(), 1, rgb_.size(), pipe_) != rgb_.size()) {
      throw std::runtime_error("ffmpeg stopped taking frames for " + path_ + " (its message is above)");
    }
  }

  void finish() override {
    if (!pipe_) throw std::runtime_error("no frame to write to " + path_ + " (is the time range inside the input?)");
    const int status = pclose(pipe_);
    pipe_ = nullptr;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::error_code ec;
      std::filesystem::remove(tmp_, ec);
      throw std::runtime_error("ffmpeg failed writing " + path_ +
                               (WIFEXITED(status) && WEXITSTATUS(status) == 127
                                    ? " (ffmpeg not found: scripts/install-deps.sh installs it)"
                                    : " (its message is above)"));
    }
    std::filesystem::rename(tmp_, path_);
  }

 private:
  void start(int width, int height) {
    width_ = width;
    height_ = height;
    // A dead ffmpeg must show as a failed write, not kill pltrack with SIGPIPE.
    std::signal(SIGPIPE, SIG_IGN);
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.6g", fps_);
    // yuv420p (what players expect) needs even sizes: pad by one pixel if odd.
    const std::string cmd = "ffmpeg -hide_banner -loglevel error -nostdin -y -f rawvideo -pix_fmt rgb24 -s " +
                            std::to_string(width) + "x" + std::to_string(height) + " -r " + rate +
                            " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -preset veryfast -crf 23"
                            " -pix_fmt yuv420p -movflags +faststart -f mp4 " +
                            shell_quote(tmp_);
    pipe_ = popen(cmd.c_str(), "w");
    if (!pipe_) throw std::runtime_error("cannot start ffmpeg for " + path_);
  }

  std::string path_;
  std::string tmp_;
  double fps_;
  FILE* pipe_ = nullptr;
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> rgb_;
};

}  // namespace

std::unique_ptr<FrameSink> make_mp4_sink(const std::string& path, double fps) {
  return std::make_unique<Mp4Sink>(path, fps);
}

}  // namespace pltrack::render
