#include "io/decompress.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <new>

namespace pltrack::io {
namespace {

// Output grows in steps: start small, double, never past max_out.
bool grow(std::vector<std::uint8_t>& out, std::size_t used, std::size_t max_out) {
  if (out.size() >= max_out) return false;
  const std::size_t want = std::max<std::size_t>(used * 2, 64 * 1024);
  out.resize(std::min(want, max_out));
  return true;
}

std::string too_big(std::size_t max_out) {
  return "packet decompresses to more than " + std::to_string(max_out) + " bytes (limit)";
}

}  // namespace

PacketDecompressor::PacketDecompressor() {
  if (LZ4F_isError(LZ4F_createDecompressionContext(&lz4_, LZ4F_VERSION))) throw std::bad_alloc();
  zstd_ = ZSTD_createDCtx();
  if (!zstd_) {
    LZ4F_freeDecompressionContext(lz4_);
    throw std::bad_alloc();
  }
  // The window a frame may ask for: 2^26 = 64 MiB, the packet limit.
  ZSTD_DCtx_setParameter(zstd_, ZSTD_d_windowLogMax, 26);
}

PacketDecompressor::~PacketDecompressor() {
  LZ4F_freeDecompressionContext(lz4_);
  ZSTD_freeDCtx(zstd_);
}

std::optional<std::string> PacketDecompressor::decompress(Codec codec, const std::uint8_t* src, std::size_t n,
                                                          std::vector<std::uint8_t>& out, std::size_t max_out) {
  return codec == Codec::Lz4 ? lz4(src, n, out, max_out) : zstd(src, n, out, max_out);
}

std::optional<std::string> PacketDecompressor::lz4(const std::uint8_t* src, std::size_t n,
                                                   std::vector<std::uint8_t>& out, std::size_t max_out) {
  LZ4F_resetDecompressionContext(lz4_);
  std::size_t in_pos = 0;
  std::size_t used = 0;
  out.resize(std::min<std::size_t>(64 * 1024, max_out));
  for (;;) {
    if (used == out.size() && !grow(out, used, max_out)) return too_big(max_out);
    std::size_t dst_size = out.size() - used;
    std::size_t src_size = n - in_pos;
    const std::size_t hint = LZ4F_decompress(lz4_, out.data() + used, &dst_size, src + in_pos, &src_size, nullptr);
    if (LZ4F_isError(hint)) return std::string("corrupt LZ4 data: ") + LZ4F_getErrorName(hint);
    in_pos += src_size;
    used += dst_size;
    if (hint == 0) break;  // frame complete
    if (in_pos == n && dst_size == 0) {
      // No input left: done only if the output buffer was not the limit.
      if (used < out.size()) return std::string("truncated LZ4 frame");
    }
    if (src_size == 0 && dst_size == 0 && used < out.size()) return std::string("LZ4 decoder made no progress");
  }
  if (in_pos != n) return std::to_string(n - in_pos) + " trailing byte(s) after the LZ4 frame";
  out.resize(used);
  return std::nullopt;
}

std::optional<std::string> PacketDecompressor::zstd(const std::uint8_t* src, std::size_t n,
                                                    std::vector<std::uint8_t>& out, std::size_t max_out) {
  ZSTD_DCtx_reset(zstd_, ZSTD_reset_session_only);
  ZSTD_inBuffer in{src, n, 0};
  std::size_t used = 0;
  out.resize(std::min<std::size_t>(64 * 1024, max_out));
  for (;;) {
    if (used == out.size() && !grow(out, used, max_out)) return too_big(max_out);
    ZSTD_outBuffer o{out.data(), out.size(), used};
    const std::size_t in_before = in.pos;
    const std::size_t ret = ZSTD_decompressStream(zstd_, &o, &in);
    if (ZSTD_isError(ret)) return std::string("corrupt Zstandard data: ") + ZSTD_getErrorName(ret);
    const bool progress = o.pos != used || in.pos != in_before;
    used = o.pos;
    if (ret == 0) break;  // frame complete
    if (!progress && used < out.size()) return std::string(in.pos == n ? "truncated Zstandard frame" : "Zstandard decoder made no progress");
  }
  if (in.pos != n) return std::to_string(n - in.pos) + " trailing byte(s) after the Zstandard frame";
  out.resize(used);
  return std::nullopt;
}

}  // namespace pltrack::io
