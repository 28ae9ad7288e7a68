// The two batch sizes of the data's path, named apart:
// - a *read chunk* is how many events a reader hands over at once (I/O and
//   decoding work in these; a backend's prepare() sees one chunk, so the
//   OpenCL filter runs per chunk);
// - a *microbatch* is the run of events a backend's process() matches
//   against one frozen geometry: it never crosses a refit tick and holds at
//   most the microbatch cap (`--batch`).
// Both only cut the work differently: outputs never depend on them.
#pragma once

#include <algorithm>
#include <cstddef>

namespace pltrack {

// Default cap of a microbatch (`pltrack track --batch`).
inline constexpr std::size_t kDefaultMicrobatch = std::size_t{1} << 16;

// Default read chunk: large enough that per-call costs vanish, small enough
// that memory stays bounded on any input.
inline constexpr std::size_t kDefaultReadChunk = std::size_t{1} << 16;

// The read chunk for a microbatch cap: at least the default, and never
// smaller than one microbatch, so that a cap above the default still gets
// whole microbatches from each chunk.
inline constexpr std::size_t read_chunk_for(std::size_t microbatch) {
  return std::max(microbatch, kDefaultReadChunk);
}

}  // namespace pltrack
