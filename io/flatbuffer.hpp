// A small bounds-checked reader of FlatBuffers tables, for the few AEDAT 4.0
// tables pltrack needs (IOHeader, EventPacket). Every offset is checked
// against the buffer before it is followed; a bad one yields nullopt, never
// a read outside the buffer. Little endian as the FlatBuffers wire format.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace pltrack::io::fb {

class Buffer {
 public:
  Buffer(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t size() const { return size_; }
  const std::uint8_t* data() const { return data_; }

  bool has(std::uint64_t pos, std::uint64_t n) const { return pos <= size_ && n <= size_ - pos; }

  std::uint64_t u(std::uint64_t pos, int bytes) const {  // caller checked has(pos, bytes)
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= std::uint64_t{data_[pos + i]} << (8 * i);
    return v;
  }
  std::optional<std::uint32_t> u32(std::uint64_t pos) const {
    if (!has(pos, 4)) return std::nullopt;
    return static_cast<std::uint32_t>(u(pos, 4));
  }

  // The root table: a uoffset at byte 0.
  std::optional<std::uint64_t> root() const {
    const auto off = u32(0);
    if (!off || !has(*off, 4)) return std::nullopt;
    return *off;
  }

  // The 4-byte file identifier after the root offset.
  std::string_view identifier() const {
    if (!has(4, 4)) return {};
    return std::string_view(reinterpret_cast<const char*>(data_ + 4), 4);
  }

  // Position of field `index` of the table at `table`: nullopt if the field
  // is absent (default value) or `valid` is set false when the table is broken.
  std::optional<std::uint64_t> field(std::uint64_t table, int index, std::uint64_t field_bytes, bool& valid) const {
    if (!has(table, 4)) return invalid(valid);
    const auto soff = static_cast<std::int32_t>(u(table, 4));
    const std::int64_t vt = static_cast<std::int64_t>(table) - soff;
    if (vt < 0 || !has(static_cast<std::uint64_t>(vt), 4)) return invalid(valid);
    const auto vtable = static_cast<std::uint64_t>(vt);
    const std::uint64_t vt_size = u(vtable, 2);
    const std::uint64_t table_size = u(vtable + 2, 2);
    if (vt_size < 4 || vt_size % 2 != 0 || !has(vtable, vt_size) || !has(table, table_size)) return invalid(valid);
    const std::uint64_t entry = 4 + 2 * static_cast<std::uint64_t>(index);
    if (entry + 2 > vt_size) return std::nullopt;  // field added later than the writer knew: default
    const std::uint64_t off = u(vtable + entry, 2);
    if (off == 0) return std::nullopt;
    if (off + field_bytes > table_size) return invalid(valid);
    return table + off;
  }

  // A vector (or string) referenced from the uoffset at `pos`: position of
  // the first element and the element count, checked to fit.
  struct Span {
    std::uint64_t begin = 0;
    std::uint64_t count = 0;
  };
  std::optional<Span> vector(std::uint64_t pos, std::uint64_t elem_bytes) const {
    const auto off = u32(pos);
    if (!off) return std::nullopt;
    const std::uint64_t vec = pos + *off;
    const auto count = u32(vec);
    if (!count) return std::nullopt;
    if (!has(vec + 4, std::uint64_t{*count} * elem_bytes)) return std::nullopt;
    return Span{vec + 4, *count};
  }
  std::optional<std::string_view> string(std::uint64_t pos) const {
    const auto s = vector(pos, 1);
    if (!s) return std::nullopt;
    return std::string_view(reinterpret_cast<const char*>(data_ + s->begin), s->count);
  }

 private:
  static std::optional<std::uint64_t> invalid(bool& valid) {
    valid = false;
    return std::nullopt;
  }
  const std::uint8_t* data_;
  std::size_t size_;
};

}  // namespace pltrack::io::fb
