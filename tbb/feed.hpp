// The whole-stream driver of the tbb backend (TbbBackend::feed): decoding
// and filtering of the next batches on a worker while the calling thread
// matches and commits the current one. Every batch reaches the filter and
// the tracker in stream order: the outputs are those of
// `while (source.next_batch(b, n)) track(b)`.
#pragma once

#include <cstddef>
#include <functional>

#include "core/batch_source.hpp"
#include "tbb/tbb_backend.hpp"

namespace pltrack {

// `track` hands a batch to the tracker that `backend` serves; it gets every
// non-empty batch, with the backend set to use its verdicts filtered ahead.
void feed_pipelined(BatchSource& source, TbbBackend& backend, std::size_t read_size, const Backend::TrackBatch& track);

}  // namespace pltrack
