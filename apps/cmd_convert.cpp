// pltrack convert: any readable event format -> text (.txt) or pltrack binary (.bin).
#include <cstdio>

#include "apps/commands.hpp"
#include "apps/common.hpp"
#include "io/writer.hpp"

namespace pltrack::cli {

int cmd_convert(Args& args) {
  const io::ReaderOptions options = take_reader_options(args);
  const bool quiet = args.flag("--quiet");
  const auto paths = args.positionals(2, 2);
  const std::string& in = paths[0];
  const std::string& out = paths[1];
  auto reader = io::open_events(in, options);
  // The writer only replaces `out` in finish(): an error before leaves an
  // existing file there untouched.
  auto writer = io::open_writer(out, reader->sensor());
  EventBatch batch;
  std::uint64_t n = 0;
  while (reader->next_batch(batch, 1 << 16)) {
    writer->write(batch);
    n += batch.size();
  }
  writer->finish();
  if (!quiet) {
    const io::ReadCounts& c = reader->counts();
    std::fprintf(stderr, "%s (%s, %dx%d) -> %s: %llu events; dropped %llu outside, %llu backwards, %llu incomplete\n",
                 in.c_str(), std::string(io::format_name(reader->format())).c_str(), reader->sensor().width,
                 reader->sensor().height, out.c_str(), static_cast<unsigned long long>(n),
                 static_cast<unsigned long long>(c.dropped_outside), static_cast<unsigned long long>(c.dropped_backwards),
                 static_cast<unsigned long long>(c.dropped_incomplete));
  }
  return 0;
}

}  // namespace pltrack::cli
