// RAII files: a reading handle that reports its byte offset, and an output
// file that only replaces its target when the whole content was written.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace pltrack::io {

class InputFile {
 public:
  // Throws InputError if the file cannot be opened.
  explicit InputFile(const std::string& path);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  // Reads up to n bytes; returns how many were read (0 at the end).
  std::size_t read(void* dst, std::size_t n);
  // Reads exactly n bytes or returns false (end of file first).
  bool read_exact(void* dst, std::size_t n);
  void seek(std::uint64_t offset);
  std::uint64_t offset() const { return offset_; }
  std::uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  std::uint64_t offset_ = 0;
  std::uint64_t size_ = 0;
};

// Writes to "<path>.tmp-<pid>" and renames onto <path> in commit(), so an
// error half way leaves any earlier file at <path> untouched. Without
// commit() the temporary file is removed. Missing parent folders are
// created. The path "-" is standard output (written as it comes).
class AtomicOutputFile {
 public:
  explicit AtomicOutputFile(std::string path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  void write(const void* data, std::size_t n);
  void write(std::string_view s) { write(s.data(), s.size()); }
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_path_;
  std::FILE* f_ = nullptr;
  bool committed_ = false;
  bool to_stdout_ = false;
};

// Writes a whole small file atomically.
void write_file_atomic(const std::string& path, std::string_view content);

}  // namespace pltrack::io
