#include "render/render_run.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "render/event_window.hpp"
#include "render/frame.hpp"
#include "render/line_rows.hpp"
#include "render/sink.hpp"

namespace pltrack::render {
namespace {

Micros to_us(double seconds) { return static_cast<Micros>(std::llround(seconds * 1e6)); }

void check(const RenderOptions& o) {
  if (!(o.fps > 0 && o.fps <= 1000)) throw std::invalid_argument("fps must be in (0, 1000]");
  if (!(o.window_ms > 0 && o.window_ms <= 1e6)) throw std::invalid_argument("window must be in (0, 1e6] ms");
  if (!(o.track_hold_ms > 0)) throw std::invalid_argument("track hold must be positive");
  if (o.from_s && o.to_s && *o.to_s < *o.from_s) throw std::invalid_argument("--to is before --from");
  if (o.out_path.empty()) throw std::invalid_argument("no output given");
}

// Frame k's time: start + k / fps, from k itself (not a sum of rounded periods), so long runs do not drift.
Micros frame_time(Micros start, std::uint64_t k, double fps) {
  return start + static_cast<Micros>(std::llround(static_cast<double>(k) * 1e6 / fps));
}

}  // namespace

RenderResult render_file(const RenderOptions& o) {
  check(o);
  auto reader = io::open_events(o.input, o.reader);
  const SensorSize sensor = reader->sensor();
  const Micros window = to_us(o.window_ms / 1e3);
  EventWindow events(*reader, window);
  std::unique_ptr<LineRowSource> tracks, truth;
  if (!o.tracks_path.empty()) tracks = std::make_unique<LineRowSource>(o.tracks_path, LineRowSource::Kind::Tracks);
  if (!o.truth_path.empty()) truth = std::make_unique<LineRowSource>(o.truth_path, LineRowSource::Kind::Truth);
  FrameBuilder frame(sensor, o.scale);
  const std::optional<Micros> first = events.first_time();
  if (!first) throw io::InputError(o.input + ": no events");
  // Opened once the input is known good: a bad input creates no output folder.
  auto sink = open_sink(o.out_path, o.fps);

  RenderResult result;
  result.width = frame.image().width();
  result.height = frame.image().height();
  const Micros start = *first + (o.from_s ? to_us(*o.from_s) : window);
  // No --to: no end but the stream's (a plain value, not an optional: GCC 12 misjudges those as uninitialized).
  const Micros end = o.to_s ? *first + to_us(*o.to_s) : std::numeric_limits<Micros>::max();
  const Micros hold = to_us(o.track_hold_ms / 1e3);
  // The truth is sampled on a grid with every line at every time: its latest group never goes stale.
  constexpr Micros kForever = std::numeric_limits<Micros>::max() / 4;

  for (std::uint64_t k = 0; sink->wants_more(); ++k) {
    const Micros t = frame_time(start, k, o.fps);
    if (t > end) break;
    events.advance(t);
    // The last frame is the last one at or before the last event (or --to).
    if (events.finished() && events.last_time() < t) break;
    frame.clear();
    for (const Event& e : events.events()) frame.add_event(e);
    if (tracks) {
      for (const LineRow& r : tracks->at(t, hold)) frame.add_line(at_time(r, t));
    }
    // The thin true lines over the tracks: a track's offset from the truth stays visible.
    if (truth) {
      for (const LineRow& r : truth->at(t, kForever)) frame.add_line(r);
    }
    frame.add_time(t - *first);
    sink->write(frame.image());
    ++result.frames;
    if (o.progress) {
      const double fraction = o.to_s && end > start ? static_cast<double>(t - start) / static_cast<double>(end - start) : -1;
      o.progress(events.read_count(), fraction);
    }
  }
  sink->finish();
  return result;
}

}  // namespace pltrack::render
