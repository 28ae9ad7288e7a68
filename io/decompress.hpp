// Bounded streaming decompression of one AEDAT 4.0 packet: LZ4 frame format
// (liblz4) or Zstandard frames (libzstd). The output never grows past the
// caller's limit, and every loop either consumes input or produces output.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

struct LZ4F_dctx_s;
struct ZSTD_DCtx_s;

namespace pltrack::io {

enum class Codec { Lz4, Zstd };

class PacketDecompressor {
 public:
  PacketDecompressor();
  ~PacketDecompressor();
  PacketDecompressor(const PacketDecompressor&) = delete;
  PacketDecompressor& operator=(const PacketDecompressor&) = delete;

  // Decompresses exactly one frame filling all of [src, src + n) into `out`
  // (resized to the decompressed size). Returns an error text (no file or
  // offset) for a corrupt, truncated or oversized frame, or trailing bytes.
  std::optional<std::string> decompress(Codec codec, const std::uint8_t* src, std::size_t n,
                                        std::vector<std::uint8_t>& out, std::size_t max_out);

 private:
  std::optional<std::string> lz4(const std::uint8_t* src, std::size_t n, std::vector<std::uint8_t>& out,
                                 std::size_t max_out);
  std::optional<std::string> zstd(const std::uint8_t* src, std::size_t n, std::vector<std::uint8_t>& out,
                                  std::size_t max_out);

  LZ4F_dctx_s* lz4_ = nullptr;
  ZSTD_DCtx_s* zstd_ = nullptr;
};

}  // namespace pltrack::io
