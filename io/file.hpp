// RAII files: a reading handle that reports its byte offset, and an output
// file that only replaces its target when the whole content was written.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace pltrack::io {

// "-" reads standard input (a pipe): see is_stream().
inline constexpr const char* kStdinPath = "-";

class InputFile {
 public:
  // Throws InputError if the file cannot be opened. "-" is standard input.
  explicit InputFile(const std::string& path);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  // Reads up to n bytes; returns how many were read (fewer only at the end).
  std::size_t read(void* dst, std::size_t n);
  // Reads up to n bytes, but returns as soon as some are there: on standard
  // input it waits only while none is (0: the end). The same as read() on a
  // file. Readers refill their buffers with it, so that live input reaches
  // the tracker as it arrives instead of waiting to fill a buffer.
  std::size_t read_some(void* dst, std::size_t n);
  // Whether a read would return without waiting (bytes are there, or the
  // end of the input is): always on a file; on standard input, whether the
  // writer has sent more than was read. A reader with events in hand
  // returns them instead of waiting for more.
  bool ready() const;
  // Reads exactly n bytes or returns false (end of file first).
  bool read_exact(void* dst, std::size_t n);
  // On standard input: backwards only within the replayed head (see
  // is_stream()), forwards by reading and discarding.
  void seek(std::uint64_t offset);
  std::uint64_t offset() const { return offset_; }
  // On standard input: kStreamSize (unknown), so that size checks pass and
  // a short input shows up as a truncated read instead.
  std::uint64_t size() const { return size_; }
  // The name errors give: the path, or "stdin".
  const std::string& path() const { return path_; }
  // Standard input: every InputFile on it starts at byte 0 and replays the
  // first kStdinReplayBytes read by any of them (format detection, then the
  // reader's header); past those, the bytes can be read once, in order.
  bool is_stream() const { return stream_; }

  static constexpr std::uint64_t kStreamSize = std::uint64_t{1} << 62;
  static constexpr std::size_t kStdinReplayBytes = std::size_t{1} << 20;

 private:
  std::size_t read_stream(unsigned char* dst, std::size_t n, bool some);

  std::string path_;
  std::FILE* f_ = nullptr;
  std::uint64_t offset_ = 0;
  std::uint64_t size_ = 0;
  bool stream_ = false;
};

// Whether `path` names something that exists and is not a regular file (a
// device such as /dev/null, a FIFO, a socket; symbolic links followed).
// Outputs go to such a target directly: a temporary file renamed onto it
// would replace the device itself (as root, `--summary /dev/null` replaced
// /dev/null by a regular file), and there is no earlier content to keep.
bool is_special_file(const std::string& path);

// The temporary name of an output while it is written: "<path>.tmp-<pid>".
std::string temporary_path(const std::string& path);
// Removes the temporaries of `path` that processes no longer running left
// behind ("<path>.tmp-<pid>" of a dead pid: a crash, a kill -9), so that a
// tracker restarted again and again does not fill the disk. Writers of
// outputs call it before they write.
void remove_stale_temporaries(const std::string& path);

// Writes an output so that it appears at <path> only whole, in commit():
// an error half way, or a crash, leaves any earlier file at <path>
// untouched. The content goes to an unnamed file in <path>'s folder
// (Linux O_TMPFILE), which the kernel frees if the process dies before
// commit(); commit() gives it the temporary name and renames it onto
// <path> (only a crash between those two steps leaves a name behind, which
// remove_stale_temporaries takes away at the next run). Where the
// filesystem has no unnamed files, the content goes to the temporary name
// from the start. Missing parent folders are created. The path "-" is
// standard output (written as it comes); a device, FIFO or socket
// (is_special_file) is written directly.
class AtomicOutputFile {
 public:
  explicit AtomicOutputFile(std::string path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  void write(const void* data, std::size_t n);
  void write(std::string_view s) { write(s.data(), s.size()); }
  // Standard output or a special file: what was written goes out now
  // (a temporary file has nowhere to go before commit()).
  void flush();
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_path_;
  std::FILE* f_ = nullptr;
  bool unnamed_ = false;  // an O_TMPFILE file: nothing at tmp_path_ until commit()
  bool committed_ = false;
  bool to_stdout_ = false;
  bool direct_ = false;  // a special file, written in place
};

// Writes a whole small file atomically.
void write_file_atomic(const std::string& path, std::string_view content);

}  // namespace pltrack::io
