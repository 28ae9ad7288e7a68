#include "io/convert.hpp"

#include "io/writer.hpp"

namespace pltrack::io {

ConvertResult convert_events(const std::string& in, const std::string& out, const ReaderOptions& options,
                             std::size_t batch, const std::function<void(std::uint64_t events)>& progress) {
  auto reader = open_events(in, options);
  auto writer = open_writer(out, reader->sensor());
  ConvertResult r;
  EventBatch b;
  while (reader->next_batch(b, batch)) {
    writer->write(b);
    r.events += b.size();
    if (progress) progress(r.events);
  }
  writer->finish();
  r.sensor = reader->sensor();
  r.format = reader->format();
  r.counts = reader->counts();
  return r;
}

}  // namespace pltrack::io
