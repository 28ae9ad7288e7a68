// pltrack replay: a recording's events to standard output at its own pace
// (times --speed), as a camera driver would send them.
#include <cstdio>
#include <string>

#include "apps/commands.hpp"
#include "apps/common.hpp"
#include "io/binary_format.hpp"
#include "io/replay.hpp"
#include "io/text_format.hpp"

namespace pltrack::cli {

int cmd_replay(Args& args) {
  const io::ReaderOptions reader = take_reader_options(args);
  io::ReplayOptions o;
  o.speed = take_number(args, "--speed").value_or(o.speed);
  o.from_s = take_number(args, "--from").value_or(o.from_s);
  o.to_s = take_number(args, "--to").value_or(o.to_s);
  if (!(o.speed > 0)) throw UsageError("--speed must be > 0");
  if (!(o.from_s >= 0) || !(o.to_s > o.from_s)) throw UsageError("needs 0 <= --from < --to");
  const double loops = take_number(args, "--loop").value_or(1);
  if (loops != static_cast<int>(loops) || loops < 1) throw UsageError("--loop must be a whole number >= 1");
  o.loops = static_cast<int>(loops);
  const std::string format = args.value("--format").value_or("bin");
  if (format != "bin" && format != "txt") throw UsageError("--format must be bin or txt");
  const bool quiet = args.flag("--quiet");
  const std::string in = args.positionals(1, 1)[0];
  auto events = io::open_events(in, reader);
  const SensorSize sensor = events->sensor();
  auto out = format == "bin" ? io::open_binary_writer("-", sensor) : io::open_text_writer("-", sensor);
  const io::ReplayFigures f = io::replay_events(
      [&, first = true]() mutable { return first ? (first = false, std::move(events)) : io::open_events(in, reader); }, *out, o);
  out->finish();
  if (!quiet) {
    std::fprintf(stderr, "%s: %llu events replayed (%.3f s of stream at %gx), at most %.1f ms late\n", in.c_str(),
                 static_cast<unsigned long long>(f.events), static_cast<double>(f.last_t - f.first_t) / 1e6, o.speed,
                 f.max_late_s * 1e3);
  }
  return 0;
}

}  // namespace pltrack::cli
