// The whole-stream driver of the tbb backend: a oneTBB pipeline that decodes
// input batch k+2, filters batch k+1 and matches + commits batch k at the
// same time. Each stage is serial and in order, so every batch reaches the
// filter and the tracker in stream order: the outputs are those of
// `while (reader.next_batch(b, n)) tracker.push(b)`.
#pragma once

#include <cstddef>
#include <functional>

#include "io/reader.hpp"
#include "tbb/tbb_backend.hpp"
#include "tracker/tracker.hpp"

namespace pltrack {

// `backend` must be the backend `tracker` drives. `before_push`, if set, sees
// every batch just before the tracker does (in stream order, one at a time).
void feed_pipelined(io::EventReader& reader, Tracker& tracker, TbbBackend& backend, std::size_t read_size,
                    const std::function<void(const EventBatch&)>& before_push = {});

}  // namespace pltrack
