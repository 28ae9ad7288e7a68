// pltrack info: the figures of an event file, as one JSON object.
#include <cstdio>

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
  while (reader->next_batch(batch, 1 << 16)) {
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
  std::printf(
      "{\"file\": %s, \"format\": \"%s\", \"width\": %d, \"height\": %d, \"events\": %llu, \"on\": %llu, "
      "\"sum_x\": %llu, \"sum_y\": %llu, \"t_first_us\": %lld, \"t_last_us\": %lld, \"dropped_outside\": %llu, "
      "\"dropped_backwards\": %llu, \"dropped_incomplete\": %llu}\n",
      io::json_quote(path).c_str(), std::string(io::format_name(reader->format())).c_str(), s.width, s.height,
      static_cast<unsigned long long>(n), static_cast<unsigned long long>(on), static_cast<unsigned long long>(sum_x),
      static_cast<unsigned long long>(sum_y), static_cast<long long>(t_first), static_cast<long long>(t_last),
      static_cast<unsigned long long>(c.dropped_outside), static_cast<unsigned long long>(c.dropped_backwards),
      static_cast<unsigned long long>(c.dropped_incomplete));
  return 0;
}

}  // namespace pltrack::cli
