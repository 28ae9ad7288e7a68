// pltrack info: the figures of an event file, as one JSON object.
#include <cstdio>

#include "core/batching.hpp"
#include "apps/commands.hpp"
#include "apps/common.hpp"
#include "io/json.hpp"

namespace pltrack::cli {

int cmd_info(Args& args) {
  const io::ReaderOptions options = take_reader_options(args);
  const std::string path = args.positionals(1, 1)[0];
  auto reader = io::open_events(path, options);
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
  const io::ReadCounts& c = reader->counts();
  io::JsonObject j;
  j.add("file", path)
      .add("format", io::format_name(reader->format()))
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
  std::printf("%s\n", j.str().c_str());
  return 0;
}

}  // namespace pltrack::cli
