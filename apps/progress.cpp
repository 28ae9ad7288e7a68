#include "apps/progress.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace pltrack::cli {

namespace {

std::string count(double n) {
  char buf[32];
  if (n >= 1e6) {
    std::snprintf(buf, sizeof buf, "%.1f M", n / 1e6);
  } else if (n >= 1e3) {
    std::snprintf(buf, sizeof buf, "%.1f k", n / 1e3);
  } else {
    std::snprintf(buf, sizeof buf, "%.0f", n);
  }
  return buf;
}

}  // namespace

std::string progress_line(std::uint64_t events, double seconds, double fraction) {
  const double rate = seconds > 0 ? static_cast<double>(events) / seconds : 0;
  std::string s = count(static_cast<double>(events)) + " events, " + count(rate) + " events/s";
  if (fraction >= 0 && fraction <= 1) {
    char buf[64];
    std::snprintf(buf, sizeof buf, ", %.0f%%", fraction * 100);
    s += buf;
    if (fraction > 0.001 && seconds > 0.5) {
      std::snprintf(buf, sizeof buf, ", %.0f s left", seconds * (1 - fraction) / fraction);
      s += buf;
    }
  }
  return s;
}

Progress::Progress(std::string input, bool quiet)
    : input_(std::move(input)), enabled_(!quiet && ::isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() { done(); }

// Readers do not expose their byte offset, but the kernel knows the file
// position of every descriptor: find the input's one and read its "pos".
double Progress::file_fraction() {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fd_ == -2) {
    fd_ = -1;
    const fs::path target = fs::canonical(input_, ec);
    if (ec) return -1;
    size_ = fs::file_size(target, ec);
    if (ec || size_ == 0) return -1;
    for (const auto& entry : fs::directory_iterator("/proc/self/fd", ec)) {
      std::error_code e2;
      if (fs::read_symlink(entry.path(), e2) == target) {
        fd_ = std::stoi(entry.path().filename().string());
        break;
      }
    }
  }
  if (fd_ < 0) return -1;
  std::ifstream info("/proc/self/fdinfo/" + std::to_string(fd_));
  std::string key;
  std::uint64_t pos = 0;
  if (!(info >> key >> pos) || key != "pos:") return -1;
  return std::min(1.0, static_cast<double>(pos) / static_cast<double>(size_));
}

void Progress::update(std::uint64_t events, double fraction) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  // The first call shows at once (a long run says it is running), then at most every 250 ms.
  if (shown_ && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  if (fraction < 0) fraction = file_fraction();
  const double seconds = std::chrono::duration<double>(now - start_).count();
  std::fprintf(stderr, "\r\033[K%s", progress_line(events, seconds, fraction).c_str());
  std::fflush(stderr);
  shown_ = true;
}

void Progress::done() {
  if (!shown_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace pltrack::cli
