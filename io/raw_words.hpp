// Little-endian fixed-size words from a file, read in bounded chunks, each
// with its byte offset (for error messages). Shared by the EVT 2.0 (32-bit)
// and EVT 3.0 (16-bit) readers.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "io/file.hpp"
#include "io/input_error.hpp"

namespace pltrack::io {

template <class Word>
class RawWordStream {
 public:
  static constexpr std::size_t kChunkBytes = std::size_t{1} << 18;  // 256 KiB

  explicit RawWordStream(InputFile& file)
      : file_(file),
        buf_(static_cast<std::size_t>(
            std::max<std::uint64_t>(std::min<std::uint64_t>(file.size() - std::min(file.size(), file.offset()), kChunkBytes), 8))),
        chunk_offset_(file.offset()) {}

  // Whether next() would return without waiting for the input (a word is
  // buffered, or the file has more or its end now). A reader with events in
  // hand stops when it would wait: live input reaches the tracker as it comes.
  bool ready() const { return pos_ + sizeof(Word) <= len_ || file_.ready(); }

  // Returns false at the end of the data; throws InputError for a partial
  // last word.
  bool next(Word& w, std::uint64_t& offset) {
    if (pos_ + sizeof(Word) > len_ && !refill()) return false;
    const unsigned char* p = buf_.data() + pos_;
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < sizeof(Word); ++i) v |= std::uint32_t{p[i]} << (8 * i);
    w = static_cast<Word>(v);
    offset = chunk_offset_ + pos_;
    pos_ += sizeof(Word);
    return true;
  }

 private:
  bool refill() {
    const std::size_t rest = len_ - pos_;  // < sizeof(Word) bytes of a word split across chunks
    std::memmove(buf_.data(), buf_.data() + pos_, rest);
    chunk_offset_ += pos_;
    pos_ = 0;
    len_ = rest;
    // A file fills the buffer; a pipe gives what it has (at least a word, or its end).
    while (len_ < sizeof(Word)) {
      const std::size_t got = file_.read_some(buf_.data() + len_, buf_.size() - len_);
      if (got == 0) break;
      len_ += got;
    }
    if (len_ >= sizeof(Word)) return true;
    if (len_ != 0) {
      throw InputError(file_.path() + ": byte " + std::to_string(chunk_offset_) + ": truncated " +
                       std::to_string(sizeof(Word) * 8) + "-bit event word (" + std::to_string(len_) +
                       " trailing byte(s) at the end of the file)");
    }
    return false;
  }

  InputFile& file_;
  std::vector<unsigned char> buf_;
  std::size_t pos_ = 0;
  std::size_t len_ = 0;
  std::uint64_t chunk_offset_ = 0;
};

}  // namespace pltrack::io
