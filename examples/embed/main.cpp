// Tracks the recording named on the command line with pltrack's C++ API and
// prints the rows as `pltrack track FILE --tracks -` prints them.
#include <pltrack/pltrack.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: pltrack_embed FILE\n");
    return 2;
  }
  try {
    std::fputs(pltrack::api::track_csv_header().c_str(), stdout);
    const pltrack::api::Summary s = pltrack::api::track_file(argv[1], pltrack::api::Options{}, [](const pltrack::api::TrackRow& r) {
      std::fputs(pltrack::api::track_csv(r).c_str(), stdout);
    });
    std::fprintf(stderr, "%llu events, %llu lines with an ID (%s backend)\n", static_cast<unsigned long long>(s.events),
                 static_cast<unsigned long long>(s.lines_with_id), s.backend.c_str());
  } catch (const pltrack::api::Error& e) {
    std::fprintf(stderr, "pltrack_embed: %s\n", e.what());
    return 1;
  }
  return 0;
}
