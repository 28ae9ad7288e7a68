// Progress on stderr for long runs: events done, events/s, fraction and
// time left. Only when stderr is a terminal (logs and pipes stay clean)
// and not --quiet; redrawn in place at most four times a second.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace pltrack::cli {

class Progress {
 public:
  // `input`: the file being read; when a caller knows no fraction, it is
  // the share of that file's bytes read so far.
  Progress(std::string input, bool quiet);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  bool enabled() const { return enabled_; }
  // fraction in [0, 1], or negative: take it from the input's read position.
  void update(std::uint64_t events, double fraction = -1);
  // Clears the progress line (before the final report).
  void done();

 private:
  double file_fraction();

  std::string input_;
  bool enabled_;
  bool shown_ = false;
  int fd_ = -2;  // the input's descriptor in this process (-2: not looked up yet, -1: not found)
  std::uint64_t size_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

// "12.3 M events, 4.6 M events/s, 42%, 8 s left" (no fraction: no percentage, no time left).
std::string progress_line(std::uint64_t events, double seconds, double fraction);

}  // namespace pltrack::cli
