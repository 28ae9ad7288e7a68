#include "io/file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "io/input_error.hpp"

namespace pltrack::io {

InputFile::InputFile(const std::string& path) : path_(path) {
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
  if (f_) std::fclose(f_);
}

std::size_t InputFile::read(void* dst, std::size_t n) {
  const std::size_t got = std::fread(dst, 1, n, f_);
  if (got < n && std::ferror(f_)) throw InputError(path_ + ": read error at byte " + std::to_string(offset_ + got));
  offset_ += got;
  return got;
}

bool InputFile::read_exact(void* dst, std::size_t n) { return read(dst, n) == n; }

void InputFile::seek(std::uint64_t offset) {
  if (std::fseek(f_, static_cast<long>(offset), SEEK_SET) != 0) {
    throw InputError(path_ + ": cannot seek to byte " + std::to_string(offset));
  }
  offset_ = offset;
}

AtomicOutputFile::AtomicOutputFile(std::string path) : path_(std::move(path)) {
  if (path_ == "-") {  // standard output: nothing to rename, nothing to remove
    to_stdout_ = true;
    f_ = stdout;
    return;
  }
  // Missing folders of an output are created, so "--tracks out/run1/t.csv" works as it reads.
  const std::filesystem::path parent = std::filesystem::path(path_).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) throw std::runtime_error(path_ + ": cannot create the folder " + parent.string() + ": " + ec.message());
  }
  tmp_path_ = path_ + ".tmp-" + std::to_string(::getpid());
  f_ = std::fopen(tmp_path_.c_str(), "wb");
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
    std::remove(tmp_path_.c_str());
  }
}

void AtomicOutputFile::write(const void* data, std::size_t n) {
  if (n == 0) return;
  if (std::fwrite(data, 1, n, f_) != n) throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
}

void AtomicOutputFile::commit() {
  if (committed_) return;
  if (to_stdout_) {
    if (std::fflush(stdout) != 0) throw std::runtime_error("standard output: write failed: " + std::string(std::strerror(errno)));
    committed_ = true;
    return;
  }
  const bool ok = std::fflush(f_) == 0;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok || !closed) throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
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
