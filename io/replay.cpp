#include "io/replay.hpp"

#include <cmath>
#include <stdexcept>
#include <thread>

namespace pltrack::io {

ReplayFigures replay_events(const std::function<std::unique_ptr<EventReader>()>& open, EventWriter& out,
                            const ReplayOptions& o, std::chrono::steady_clock::time_point start) {
  if (!(o.speed > 0) || !std::isfinite(o.speed)) throw std::invalid_argument("replay: speed must be > 0");
  if (!(o.from_s >= 0) || !(o.to_s > o.from_s)) throw std::invalid_argument("replay: needs 0 <= from < to");
  if (o.loops < 1) throw std::invalid_argument("replay: loops must be >= 1");
  using Clock = std::chrono::steady_clock;
  // Events due within this much of now go out together: one write and one
  // flush per wakeup instead of per event (a sleep takes about 60 us anyway).
  constexpr auto kSlack = std::chrono::microseconds(50);
  ReplayFigures f;
  EventBatch batch, due;
  Micros begin_t = 0;  // the first event written: the pace's origin
  Micros shift = 0;    // added to every time of this pass (loops after the first)
  const auto send = [&] {
    if (due.empty()) return;
    out.write(due);
    out.flush();
    if (o.on_sent) o.on_sent(due.t.back(), Clock::now());
    f.events += due.size();
    due.clear();
  };
  for (int pass = 0; pass < o.loops; ++pass) {
    auto in = open();
    bool have_first = false;
    Micros origin = 0;  // the recording's first event: from / to count from here
    Micros pass_first = 0, pass_last = 0;
    bool any = false;
    while (in->next_batch(batch, 4096)) {
      bool past_end = false;
      for (std::size_t i = 0; i < batch.size(); ++i) {
        if (!have_first) {
          origin = batch.t[i];
          have_first = true;
        }
        const double since = static_cast<double>(batch.t[i] - origin) / 1e6;
        if (since < o.from_s) continue;
        if (since >= o.to_s) {
          past_end = true;
          break;
        }
        if (!any) pass_first = batch.t[i];
        any = true;
        pass_last = batch.t[i];
        const Micros t = batch.t[i] + shift;
        if (f.events == 0 && due.empty()) {
          begin_t = t;
          f.first_t = t;
        }
        const double s = static_cast<double>(t - begin_t) / 1e6 / o.speed;
        const Clock::time_point when = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
        Clock::time_point now = Clock::now();
        if (when > now + kSlack) {
          send();
          std::this_thread::sleep_until(when);
          now = Clock::now();
        }
        f.max_late_s = std::max(f.max_late_s, std::chrono::duration<double>(now - when).count());
        Event e = batch[i];
        e.t = t;
        due.push_back(e);
        f.last_t = t;
        if (due.size() >= 4096) send();  // behind the pace: what is due goes out in bounded writes
      }
      if (past_end) break;
    }
    if (!any) break;
    // The next pass follows this one: its first event one millisecond after this one's last.
    shift += pass_last - pass_first + 1000;
  }
  send();
  return f;
}

}  // namespace pltrack::io
