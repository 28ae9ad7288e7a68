#include "io/file.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "io/input_error.hpp"

namespace pltrack::io {

namespace {

// What has come from standard input so far: its first bytes (kept so that
// detection and the reader can both read the header) and the total count.
struct StdinState {
  std::vector<unsigned char> head;
  std::uint64_t consumed = 0;
};

StdinState& stdin_state() {
  static StdinState s;
  return s;
}

}  // namespace

InputFile::InputFile(const std::string& path) : path_(path) {
  if (path == kStdinPath) {
    path_ = "stdin";
    stream_ = true;  // read with read(2) on STDIN_FILENO
    size_ = kStreamSize;
    return;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a folder, not an event file");
  f_ = std::fopen(path.c_str(), "rb");
  if (!f_) throw InputError(path + ": cannot open: " + std::strerror(errno));
  if (std::fseek(f_, 0, SEEK_END) == 0) {
    const long end = std::ftell(f_);
    if (end > 0) size_ = static_cast<std::uint64_t>(end);
  }
  std::fseek(f_, 0, SEEK_SET);
}

InputFile::~InputFile() {
  if (f_ && !stream_) std::fclose(f_);
}

// Standard input is read with read(2), not stdio: fread waits until it has
// every byte asked for, and a live stream would wait for a buffer to fill.
std::size_t InputFile::read_stream(unsigned char* dst, std::size_t n, bool some) {
  StdinState& s = stdin_state();
  std::size_t done = 0;
  while (done < n) {
    if (some && done > 0) break;  // what is there, now
    if (offset_ < s.head.size()) {
      const std::size_t k = std::min<std::size_t>(n - done, static_cast<std::size_t>(s.head.size() - offset_));
      std::memcpy(dst + done, s.head.data() + offset_, k);
      done += k;
      offset_ += k;
      continue;
    }
    if (offset_ < s.consumed) {
      throw InputError(path_ + ": byte " + std::to_string(offset_) +
                       ": cannot read standard input twice past its first " + std::to_string(kStdinReplayBytes) +
                       " bytes");
    }
    unsigned char discard[4096];
    const bool skipping = offset_ > s.consumed;  // a forward seek, done lazily
    unsigned char* to = skipping ? discard : dst + done;
    const std::size_t want =
        skipping ? static_cast<std::size_t>(std::min<std::uint64_t>(sizeof discard, offset_ - s.consumed)) : n - done;
    const ssize_t r = ::read(STDIN_FILENO, to, want);
    if (r < 0) {
      if (errno == EINTR) continue;
      throw InputError(path_ + ": read error at byte " + std::to_string(s.consumed) + ": " + std::strerror(errno));
    }
    const auto got = static_cast<std::size_t>(r);
    // Still capturing the head only while nothing has gone past it.
    if (s.head.size() == s.consumed && s.head.size() < kStdinReplayBytes) {
      const std::size_t keep = std::min<std::size_t>(got, kStdinReplayBytes - s.head.size());
      s.head.insert(s.head.end(), to, to + keep);
    }
    s.consumed += got;
    if (!skipping) {
      done += got;
      offset_ += got;
    }
    if (got == 0) break;  // end of input
  }
  return done;
}

std::size_t InputFile::read(void* dst, std::size_t n) {
  if (stream_) return read_stream(static_cast<unsigned char*>(dst), n, false);
  const std::size_t got = std::fread(dst, 1, n, f_);
  if (got < n && std::ferror(f_)) throw InputError(path_ + ": read error at byte " + std::to_string(offset_ + got));
  offset_ += got;
  return got;
}

std::size_t InputFile::read_some(void* dst, std::size_t n) {
  if (stream_) return read_stream(static_cast<unsigned char*>(dst), n, true);
  return read(dst, n);
}

bool InputFile::ready() const {
  if (!stream_) return true;
  const StdinState& s = stdin_state();
  if (offset_ < s.head.size() || offset_ > s.consumed) return true;  // replayed bytes; a skip is done by reading
  pollfd p{STDIN_FILENO, POLLIN, 0};
  return ::poll(&p, 1, 0) > 0;  // POLLIN, or POLLHUP / POLLERR: the end, or an error, comes at once too
}

bool InputFile::read_exact(void* dst, std::size_t n) { return read(dst, n) == n; }

void InputFile::seek(std::uint64_t offset) {
  if (stream_) {
    const StdinState& s = stdin_state();
    if (offset > s.head.size() && offset < s.consumed) {
      throw InputError(path_ + ": cannot go back to byte " + std::to_string(offset) + " of standard input");
    }
    offset_ = offset;  // forwards: read_stream() discards up to here
    return;
  }
  if (std::fseek(f_, static_cast<long>(offset), SEEK_SET) != 0) {
    throw InputError(path_ + ": cannot seek to byte " + std::to_string(offset));
  }
  offset_ = offset;
}

bool is_special_file(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  return !ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st) &&
         !std::filesystem::is_directory(st);
}

std::string temporary_path(const std::string& path) { return path + ".tmp-" + std::to_string(::getpid()); }

void remove_stale_temporaries(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string prefix = p.filename().string() + ".tmp-";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    // ESRCH: no such process. A live one (or one we may not signal: EPERM) keeps its file.
    if (pid > 0 && pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) fs::remove(e.path(), ec);
  }
}

AtomicOutputFile::AtomicOutputFile(std::string path) : path_(std::move(path)) {
  if (path_ == "-") {  // standard output: nothing to rename, nothing to remove
    to_stdout_ = true;
    f_ = stdout;
    return;
  }
  if (is_special_file(path_)) {  // /dev/null, a FIFO: written in place, never replaced
    direct_ = true;
    f_ = std::fopen(path_.c_str(), "wb");
    if (!f_) throw std::runtime_error(path_ + ": cannot write: " + std::strerror(errno));
    return;
  }
  // Missing folders of an output are created, so "--tracks out/run1/t.csv" works as it reads.
  const std::filesystem::path parent = std::filesystem::path(path_).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) throw std::runtime_error(path_ + ": cannot create the folder " + parent.string() + ": " + ec.message());
  }
  remove_stale_temporaries(path_);
  tmp_path_ = temporary_path(path_);
#ifdef O_TMPFILE
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  const int fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
  if (fd >= 0) {
    f_ = ::fdopen(fd, "wb");
    if (!f_) ::close(fd);
    unnamed_ = f_ != nullptr;
  }
#endif
  if (!f_) f_ = std::fopen(tmp_path_.c_str(), "wb");  // no unnamed files here: a named temporary
  if (!f_) throw std::runtime_error(path_ + ": cannot write: " + std::strerror(errno));
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 20);
}

AtomicOutputFile::~AtomicOutputFile() {
  if (to_stdout_) {
    std::fflush(stdout);
    return;
  }
  if (!committed_) {
    if (f_) std::fclose(f_);
    if (!direct_ && !unnamed_) std::remove(tmp_path_.c_str());
  }
}

void AtomicOutputFile::write(const void* data, std::size_t n) {
  if (n == 0) return;
  if (std::fwrite(data, 1, n, f_) != n) throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
}

void AtomicOutputFile::flush() {
  if (!(to_stdout_ || direct_) || !f_) return;
  if (std::fflush(f_) != 0) throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
}

void AtomicOutputFile::commit() {
  if (committed_) return;
  if (to_stdout_) {
    if (std::fflush(stdout) != 0) throw std::runtime_error("standard output: write failed: " + std::string(std::strerror(errno)));
    committed_ = true;
    return;
  }
  const bool ok = std::fflush(f_) == 0;
  if (!ok) throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
  if (unnamed_) {
    // The unnamed file gets its temporary name (it must be open for that),
    // then the name moves onto the target as for a named temporary.
    const std::string self = "/proc/self/fd/" + std::to_string(::fileno(f_));
    std::remove(tmp_path_.c_str());  // a leftover of a pid reused: linkat does not replace
    if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, tmp_path_.c_str(), AT_SYMLINK_FOLLOW) != 0) {
      throw std::runtime_error(path_ + ": cannot name the temporary file: " + std::strerror(errno));
    }
    unnamed_ = false;  // from here on a failure removes the name
  }
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!closed) throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
  if (direct_) {
    committed_ = true;
    return;
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    throw std::runtime_error(path_ + ": cannot rename temporary file: " + std::strerror(errno));
  }
  committed_ = true;
}

void write_file_atomic(const std::string& path, std::string_view content) {
  AtomicOutputFile f(path);
  f.write(content);
  f.commit();
}

}  // namespace pltrack::io
