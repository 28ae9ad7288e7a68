// libFuzzer target for one event reader, chosen at compile time with
// -DPLTRACK_FUZZ_READER=<factory> (open_text_reader, open_binary_reader,
// open_evt2_reader, open_evt3_reader, open_aedat4_reader, open_rosbag_reader,
// open_hdf5_reader, open_hdf5_pipe_reader, open_events).
// Each input is written to a scratch file (the readers take paths) and read
// to the end three times: strict, with drop_invalid, and with time_markers
// (EVT 2.0 / 3.0 time words as batch times). Anything but a clean read
// or an io::InputError is a bug: another exception, a crash, a sanitizer
// report, a hang, unbounded memory, or an event that breaks the reader
// contract (outside the sensor, backwards in time, batch too big).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "io/aedat4_format.hpp"
#include "io/binary_format.hpp"
#include "io/evt2_format.hpp"
#include "io/evt3_format.hpp"
#include "io/hdf5_format.hpp"
#include "io/reader.hpp"
#include "io/rosbag_format.hpp"
#include "io/text_format.hpp"

#ifndef PLTRACK_FUZZ_READER
#error "define PLTRACK_FUZZ_READER"
#endif

namespace {

const std::string& scratch_path() {
  static const std::string path = [] {
    const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    return std::string(dir) + "/pltrack-fuzz-" + std::to_string(getpid()) + ".in";
  }();
  return path;
}

[[noreturn]] void contract(const char* what) {
  std::fprintf(stderr, "reader contract broken: %s\n", what);
  std::abort();
}

void read_all(const std::string& path, bool drop, bool markers, std::size_t batch) {
  pltrack::io::ReaderOptions o;
  o.drop_invalid = drop;
  o.time_markers = markers;
  try {
    auto r = pltrack::io::PLTRACK_FUZZ_READER(path, o);
    const pltrack::SensorSize s = r->sensor();
    if (s.width < 1 || s.height < 1) contract("empty sensor");
    pltrack::EventBatch b;
    bool have_last = false;
    pltrack::Micros last = 0;
    while (r->next_batch(b, batch)) {
      if (b.size() > batch || (b.empty() && b.time_floor == pltrack::kNever)) contract("batch size");
      if (!markers && b.time_floor != pltrack::kNever) contract("a batch time without time_markers");
      for (std::size_t i = 0; i < b.size(); ++i) {
        if (b.x[i] >= s.width || b.y[i] >= s.height) contract("event outside the sensor");
        if (b.p[i] > 1) contract("polarity not 0/1");
        if (have_last && b.t[i] < last) contract("time going backwards");
        last = b.t[i];
        have_last = true;
      }
      // No later event before a batch's time (the tracker has run its ticks).
      if (b.time_floor != pltrack::kNever) {
        if (have_last && b.time_floor < last && b.t.empty()) contract("batch time going backwards");
        if (!have_last || b.time_floor > last) last = b.time_floor;
        have_last = true;
      }
    }
    if (r->next_batch(b, batch) || !b.empty()) contract("events after the end");
  } catch (const pltrack::io::InputError& e) {
    const std::string msg = e.what();
    if (msg.rfind(path + ": ", 0) != 0) contract("InputError without the file name");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  const std::size_t batch = 1 + size % 13;  // small, varying: exercises resumption mid-vector / mid-packet
  // PLTRACK_FUZZ_ONE_READ=1: one of the three reads per input, chosen by its
  // size, for readers whose decoding costs far more than the checks after it
  // (libhdf5 in a campaign of whole HDF5 files): the modes differ only in
  // those checks, so this triples the inputs a second.
  static const bool one_read = std::getenv("PLTRACK_FUZZ_ONE_READ") != nullptr;
  const std::size_t mode = size % 3;
  if (!one_read || mode == 0) read_all(path, false, false, batch);
  if (!one_read || mode == 1) read_all(path, true, false, batch);
  if (!one_read || mode == 2) read_all(path, false, true, batch);
  return 0;
}
