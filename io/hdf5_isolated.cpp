// libhdf5 in a helper process. libhdf5 1.10 crashes on some malformed files
// (heap overflows and SEGVs on object headers, docs/formats.md), and it is
// not thread-safe in Debian's build. So the reader starts the helper
// `pltrack-hdf5-reader FILE` (apps/hdf5_helper.cpp), which decodes the
// columns with open_local_hdf5_columns and writes them to a pipe; a crash of
// the helper is then an InputError of the reader, never a crash of the
// tracker. posix_spawn, not fork: the caller may have threads.
//
// The pipe carries records of 32-bit words (host byte order: both ends are
// this build):
//   header  kHeader, kVersion, width, height, t_offset (2 words), size (2 words)
//   chunk   kChunk, n, then n int64 of t, of x, of y, of p
//   failure kFailure, bytes of where, bytes of what, then both strings
//   end     kEnd
#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <new>

#include "io/hdf5_columns.hpp"
#include "io/hdf5_format.hpp"

extern char** environ;

namespace pltrack::io {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kHeader = 0x31354850;  // "PH51"
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kChunk = 0x4b4e4843;   // "CHNK"
constexpr std::uint32_t kFailure = 0x4c494146; // "FAIL"
constexpr std::uint32_t kEnd = 0x21444e45;     // "END!"
constexpr std::uint32_t kMaxText = 1 << 16;
constexpr const char* kHelperName = "pltrack-hdf5-reader";
// The helper's exit code when it ran out of memory (its address space is limited).
constexpr int kExitOutOfMemory = 3;
// A helper that sends nothing for this long while the reader waits is
// stopped: libhdf5 looping on a malformed file would otherwise hang the
// read. Between two chunks of 65536 events a working helper takes
// milliseconds. $PLTRACK_HDF5_STALL_S overrides it (0: wait for ever).
constexpr int kDefaultStallSeconds = 60;

// ---- the helper's side ----

class PipeWriter {
 public:
  explicit PipeWriter(int fd) : fd_(fd) {}
  void words(std::initializer_list<std::uint32_t> w) { bytes(std::data(w), w.size() * 4); }
  void bytes(const void* p, std::size_t n) {
    const char* c = static_cast<const char*>(p);
    while (n > 0) {
      const ssize_t k = ::write(fd_, c, n);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) std::_Exit(1);  // the reader went away: nothing to tell
      c += k;
      n -= static_cast<std::size_t>(k);
    }
  }

 private:
  int fd_;
};

std::uint32_t lo(std::uint64_t v) { return static_cast<std::uint32_t>(v); }
std::uint32_t hi(std::uint64_t v) { return static_cast<std::uint32_t>(v >> 32); }

// ---- the reader's side ----

// The stall limit in milliseconds (0: none), from $PLTRACK_HDF5_STALL_S.
int stall_limit_ms() {
  const char* env = std::getenv("PLTRACK_HDF5_STALL_S");
  if (env == nullptr || *env == '\0') return kDefaultStallSeconds * 1000;
  char* end = nullptr;
  errno = 0;
  const long s = std::strtol(env, &end, 10);
  if (errno != 0 || *end != '\0' || s < 0 || s > 24 * 3600) {
    throw Hdf5Failure{"byte 0", std::string("PLTRACK_HDF5_STALL_S is \"") + env +
                                    "\": it must be whole seconds, 0 to 86400 (0: no limit)"};
  }
  return static_cast<int>(s) * 1000;
}

std::string signal_text(int sig) {
  const char* name = ::strsignal(sig);
  return "signal " + std::to_string(sig) + (name ? std::string(", ") + name : std::string());
}

class IsolatedColumns final : public Hdf5Columns {
 public:
  // Starts `helper` for `path` and reads its pipe.
  IsolatedColumns(const std::string& path, const std::string& helper) : helper_(helper), stall_ms_(stall_limit_ms()) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw Hdf5Failure{"byte 0", std::string("cannot make a pipe: ") + std::strerror(errno)};
    read_fd_ = fds[0];
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    std::string arg0 = helper, arg1 = path;
    char* argv[] = {arg0.data(), arg1.data(), nullptr};
    const int rc = ::posix_spawn(&pid_, helper.c_str(), &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    if (rc != 0) {
      pid_ = -1;
      ::close(read_fd_);
      throw Hdf5Failure{"byte 0", "cannot start the HDF5 reader " + helper + ": " + std::strerror(rc)};
    }
    start();
  }

  // Reads records that are already in `fd` (which it closes), with no
  // process behind them: what the hdf5pipe fuzz target feeds.
  IsolatedColumns(int fd, const std::string& name) : helper_(name), read_fd_(fd) { start(); }

  ~IsolatedColumns() override { stop(); }
  IsolatedColumns(const IsolatedColumns&) = delete;
  IsolatedColumns& operator=(const IsolatedColumns&) = delete;

  const Hdf5Header& header() const override { return header_; }

  bool next_chunk(Hdf5Chunk& chunk) override {
    if (done_) return false;
    const std::string where = "event " + std::to_string(read_);
    std::uint32_t tag = 0;
    if (!read_record(tag)) throw ended(where);
    if (tag == kEnd) {
      // An end before the header's count of events would cut the file short unseen.
      if (read_ != header_.size) unexpected(tag, where);
      // Every column came through and is checked here; how the helper ends
      // after that (libhdf5's clean-up at exit) does not change the events.
      done_ = true;
      reap();
      return false;
    }
    if (tag != kChunk) unexpected(tag, where);
    std::uint32_t n = 0;
    if (!read_exact(&n, 4)) throw ended(where);
    if (n == 0 || n > kHdf5ChunkEvents || read_ + n > header_.size) unexpected(tag, where);
    for (auto& column : chunk) {
      column.resize(n);
      if (!read_exact(column.data(), n * sizeof(std::int64_t))) throw ended(where);
    }
    read_ += n;
    return true;
  }

 private:
  void start() {
    try {
      read_header();
    } catch (...) {
      stop();  // no destructor runs for an object whose constructor throws
      throw;
    }
  }

  void read_header() {
    std::uint32_t w[8];
    if (!read_record(w[0])) throw ended("byte 0");
    if (w[0] != kHeader) unexpected(w[0], "byte 0");
    if (!read_exact(w + 1, 7 * 4)) throw ended("byte 0");
    if (w[1] != kVersion) throw Hdf5Failure{"byte 0", "the HDF5 reader " + helper_ + " is of another pltrack version"};
    // What the helper checked (io/hdf5_local.cpp), checked again: nothing
    // from the pipe is trusted.
    const bool none = w[2] == 0 && w[3] == 0;
    const bool valid = w[2] >= 1 && w[3] >= 1 && w[2] <= kHdf5MaxSide && w[3] <= kHdf5MaxSide;
    if (!none && !valid) unexpected(w[0], "byte 0");
    header_.stored = SensorSize{static_cast<int>(w[2]), static_cast<int>(w[3])};
    header_.t_offset = static_cast<Micros>(w[4] | std::uint64_t{w[5]} << 32);
    header_.size = w[6] | std::uint64_t{w[7]} << 32;
  }

  void stop() {
    if (read_fd_ >= 0) ::close(read_fd_);
    read_fd_ = -1;
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);  // it may still be writing; its output is no longer wanted
      reap();
    }
  }

  // Reads a record's tag; a failure record is thrown as the helper's
  // Hdf5Failure. False at the end of the pipe.
  bool read_record(std::uint32_t& tag) {
    if (!read_exact(&tag, 4)) return false;
    if (tag != kFailure) return true;
    std::uint32_t len[2];
    if (!read_exact(len, sizeof len)) return false;
    if (len[0] > kMaxText || len[1] > kMaxText) unexpected(tag, "byte 0");
    Hdf5Failure f;
    f.where.resize(len[0]);
    f.what.resize(len[1]);
    if (!read_exact(f.where.data(), len[0]) || !read_exact(f.what.data(), len[1])) return false;
    throw f;
  }

  bool read_exact(void* p, std::size_t n) {
    char* c = static_cast<char*>(p);
    while (n > 0) {
      if (pid_ > 0 && stall_ms_ > 0) {  // a helper: it must send something within the limit
        pollfd pfd{read_fd_, POLLIN, 0};
        const int r = ::poll(&pfd, 1, stall_ms_);
        if (r < 0 && errno == EINTR) continue;
        if (r == 0) {
          stalled_ = true;
          ::kill(pid_, SIGKILL);
          return false;
        }
      }
      const ssize_t k = ::read(read_fd_, c, n);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) return false;
      c += k;
      n -= static_cast<std::size_t>(k);
    }
    return true;
  }

  // The pipe ended without the end record: the helper crashed (libhdf5 on
  // a malformed file), ran out of memory, or could not run.
  Hdf5Failure ended(const std::string& where) {
    const int status = reap();
    std::string why;
    if (stalled_) {
      why = "libhdf5 sent nothing for " + std::to_string(stall_ms_ / 1000) +
            " s on this file, so the HDF5 reader process was stopped (PLTRACK_HDF5_STALL_S sets the limit): the file "
            "may be malformed";
    } else if (WIFSIGNALED(status)) {
      why = "libhdf5 crashed on this file (the HDF5 reader process ended with " + signal_text(WTERMSIG(status)) +
            "): the file is malformed";
    } else if (WIFEXITED(status) && WEXITSTATUS(status) == kExitOutOfMemory) {
      why = "libhdf5 ran out of memory on this file (the HDF5 reader's limit): the file is malformed";
    } else {
      why = "the HDF5 reader " + helper_ + " ended with exit code " +
            std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + " without reading the file";
    }
    return Hdf5Failure{where, why};
  }

  [[noreturn]] void unexpected(std::uint32_t tag, const std::string& where) {
    throw Hdf5Failure{where, "the HDF5 reader " + helper_ + " sent something unexpected (record " + std::to_string(tag) +
                                 "): it may be of another pltrack version"};
  }

  int reap() {
    int status = 0;
    if (pid_ <= 0) return status_;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    status_ = status;
    return status;
  }

  std::string helper_;
  int stall_ms_ = 0;  // 0: no limit (records from a file, or PLTRACK_HDF5_STALL_S=0)
  bool stalled_ = false;
  int read_fd_ = -1;
  pid_t pid_ = -1;
  int status_ = 0;
  Hdf5Header header_;
  std::uint64_t read_ = 0;  // events received
  bool done_ = false;
};

bool is_executable(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

std::string find_hdf5_helper() {
  if (const char* env = std::getenv("PLTRACK_HDF5_HELPER"); env && *env) {
    return std::string(env) == "in-process" ? std::string() : std::string(env);
  }
  // Where this code is: the shared library (the Python module, libpltrack)
  // or, linked statically, the executable.
  std::vector<fs::path> images;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&find_hdf5_helper), &info) != 0 && info.dli_fname &&
      std::strchr(info.dli_fname, '/')) {
    images.emplace_back(info.dli_fname);
  }
  images.emplace_back("/proc/self/exe");
  for (const fs::path& image : images) {
    std::error_code ec;
    const fs::path real = fs::canonical(image, ec);
    if (ec) continue;
    const fs::path dir = real.parent_path();
    if (is_executable(dir / kHelperName)) return (dir / kHelperName).string();  // beside it (a Python package)
    for (fs::path d = dir; !d.empty(); d = d.parent_path()) {
      const fs::path candidate = d / "libexec" / "pltrack" / kHelperName;
      if (is_executable(candidate)) return candidate.string();
      if (d == d.root_path()) break;
    }
  }
  return {};
}

std::unique_ptr<Hdf5Columns> open_isolated_hdf5_columns(const std::string& path, const std::string& helper) {
  return std::make_unique<IsolatedColumns>(path, helper);
}

std::unique_ptr<Hdf5Columns> open_hdf5_pipe_columns(const std::string& records) {
  const int fd = ::open(records.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Hdf5Failure{"byte 0", std::string("cannot open: ") + std::strerror(errno)};
  return std::make_unique<IsolatedColumns>(fd, "(records of " + records + ")");
}

std::unique_ptr<Hdf5Columns> open_hdf5_columns(const std::string& path) {
  const std::string helper = find_hdf5_helper();
  return helper.empty() ? open_local_hdf5_columns(path) : open_isolated_hdf5_columns(path, helper);
}

int write_hdf5_columns(const std::string& path, int fd) {
  PipeWriter out(fd);
  try {
    auto columns = open_local_hdf5_columns(path);
    const Hdf5Header& h = columns->header();
    const auto t = static_cast<std::uint64_t>(h.t_offset);
    out.words({kHeader, kVersion, static_cast<std::uint32_t>(h.stored.width), static_cast<std::uint32_t>(h.stored.height),
               lo(t), hi(t), lo(h.size), hi(h.size)});
    Hdf5Chunk chunk;
    while (columns->next_chunk(chunk)) {
      out.words({kChunk, static_cast<std::uint32_t>(chunk[0].size())});
      for (const auto& column : chunk) out.bytes(column.data(), column.size() * sizeof(std::int64_t));
    }
    out.words({kEnd});
  } catch (const Hdf5Failure& f) {
    const std::string where = f.where.substr(0, kMaxText), what = f.what.substr(0, kMaxText);
    out.words({kFailure, static_cast<std::uint32_t>(where.size()), static_cast<std::uint32_t>(what.size())});
    out.bytes(where.data(), where.size());
    out.bytes(what.data(), what.size());
  } catch (const std::bad_alloc&) {
    return kExitOutOfMemory;
  }
  return 0;
}

}  // namespace pltrack::io
