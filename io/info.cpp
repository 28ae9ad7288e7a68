#include "io/info.hpp"

#include "core/batching.hpp"
#include "io/json.hpp"

namespace pltrack::io {

std::string info_json(const std::string& path, const ReaderOptions& options) {
  auto reader = open_events(path, options);
  std::uint64_t n = 0, on = 0, sum_x = 0, sum_y = 0;
  Micros t_first = 0, t_last = 0;
  EventBatch batch;
  while (reader->next_batch(batch, kDefaultReadChunk)) {
    if (n == 0) t_first = batch.t.front();
    t_last = batch.t.back();
    n += batch.size();
    for (std::size_t i = 0; i < batch.size(); ++i) {
      on += batch.p[i];
      sum_x += batch.x[i];
      sum_y += batch.y[i];
    }
  }
  const SensorSize s = reader->sensor();
  const ReadCounts& c = reader->counts();
  JsonObject j;
  j.add("file", path)
      .add("format", format_name(reader->format()))
      .add("width", s.width)
      .add("height", s.height)
      .add("events", n)
      .add("on", on)
      .add("sum_x", sum_x)
      .add("sum_y", sum_y)
      .add("t_first_us", t_first)
      .add("t_last_us", t_last)
      .add("dropped_outside", c.dropped_outside)
      .add("dropped_backwards", c.dropped_backwards)
      .add("dropped_incomplete", c.dropped_incomplete);
  return j.str();
}

}  // namespace pltrack::io
