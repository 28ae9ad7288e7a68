// pltrack convert: any readable event format -> text (.txt), pltrack binary (.bin) or HDF5 (.h5, .hdf5).
#include <cstdio>

#include "apps/commands.hpp"
#include "apps/common.hpp"
#include "apps/progress.hpp"
#include "io/convert.hpp"

namespace pltrack::cli {

int cmd_convert(Args& args) {
  const io::ReaderOptions options = take_reader_options(args);
  const bool quiet = args.flag("--quiet");
  const auto paths = args.positionals(2, 2);
  const std::string& in = paths[0];
  const std::string& out = paths[1];
  Progress progress(in, quiet);
  const io::ConvertResult r =
      io::convert_events(in, out, options, kDefaultReadChunk, [&](std::uint64_t events) { progress.update(events); });
  progress.done();
  if (!quiet) {
    const io::ReadCounts& c = r.counts;
    std::fprintf(stderr, "%s (%s, %dx%d) -> %s: %llu events; dropped %llu outside, %llu backwards, %llu incomplete\n",
                 in.c_str(), std::string(io::format_name(r.format)).c_str(), r.sensor.width, r.sensor.height,
                 out.c_str(), static_cast<unsigned long long>(r.events),
                 static_cast<unsigned long long>(c.dropped_outside), static_cast<unsigned long long>(c.dropped_backwards),
                 static_cast<unsigned long long>(c.dropped_incomplete));
  }
  return 0;
}

}  // namespace pltrack::cli
