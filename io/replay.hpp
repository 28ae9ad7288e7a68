// Replaying a recording at its own pace, like `rosbag play`: what `pltrack
// replay` does, so that a live pipeline can be tried without a camera
// (`pltrack replay rec.raw | pltrack track - --tracks -`), and what the
// latency benchmark feeds the tracker with (bench/latency.cpp).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>

#include "io/reader.hpp"
#include "io/writer.hpp"

namespace pltrack::io {

struct ReplayOptions {
  double speed = 1.0;  // stream seconds per wall second (> 0)
  // The part of the recording, in seconds since its first event: [from, to).
  double from_s = 0;
  double to_s = std::numeric_limits<double>::infinity();
  // Passes over that part (a soak, an overload test): each next pass
  // follows the one before, its times shifted to start 1 ms after the
  // previous pass's last event.
  int loops = 1;
  // Called after each write with the last event time written and when it
  // went out (the latency benchmark times ticks from it); may be empty.
  std::function<void(Micros last_t, std::chrono::steady_clock::time_point sent)> on_sent;
};

struct ReplayFigures {
  std::uint64_t events = 0;   // written
  Micros first_t = 0;         // the time of the first event written (the pace's origin)
  Micros last_t = 0;
  double max_late_s = 0;      // the most an event was written after it was due
};

// Writes the events of the recording `open` opens (once per pass) to `out`, each no earlier than
// (t - first_t) / speed after `start` (first_t: the first event written),
// and flushes `out` whenever it waits, so that events leave as they fall
// due. Events are written in batches of what is due (at high rates many
// per wakeup). `out` is not finished: the caller does that.
ReplayFigures replay_events(const std::function<std::unique_ptr<EventReader>()>& open, EventWriter& out,
                            const ReplayOptions& options,
                            std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now());

}  // namespace pltrack::io
