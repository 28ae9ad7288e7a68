// Round trips through the writers, and the binary reader's errors.
#include <gtest/gtest.h>

#include "io/binary_format.hpp"
#include "io/convert.hpp"
#include "io/writer.hpp"
#include "tests/io/io_test_util.hpp"
#include "tests/io/sample_files.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::test {
namespace {

// Reads `in` and writes every event to `out` (format from the extension).
void convert(const std::string& in, const std::string& out, const io::ReaderOptions& o = {}) {
  io::convert_events(in, out, o, 1000);
}

const char* kCanonicalText =
    "1744227144.732712 219 244 0\n"
    "1744227144.732712 0 0 1\n"
    "1744227144.732713 345 259 1\n"
    "1744227145.000000 10 20 0\n";

TEST(RoundTrip, TextBinaryTextIsByteIdentical) {
  TempDir d;
  write_bytes(d.file("a.txt"), kCanonicalText);
  convert(d.file("a.txt"), d.file("a.bin"));
  EXPECT_EQ(io::detect_format(d.file("a.bin")), io::Format::Binary);
  EXPECT_EQ(read_bytes(d.file("a.bin")).size(), io::kBinaryHeaderBytes + 8 * 4);
  convert(d.file("a.bin"), d.file("b.txt"));
  EXPECT_EQ(read_bytes(d.file("b.txt")), kCanonicalText);
  convert(d.file("a.bin"), d.file("b.bin"));
  EXPECT_EQ(read_bytes(d.file("b.bin")), read_bytes(d.file("a.bin")));
}

TEST(RoundTrip, AprilTagFileTextBinaryText) {
  PLTRACK_REQUIRE_DATA("davis346_apriltag.txt");
  TempDir d;
  convert(data_file("davis346_apriltag.txt"), d.file("a.bin"));
  convert(d.file("a.bin"), d.file("a.txt"));
  // The shared file is in the writer's canonical form (6 decimals).
  const std::string original = read_bytes(data_file("davis346_apriltag.txt"));
  const std::string back = read_bytes(d.file("a.txt"));
  EXPECT_EQ(back.size(), original.size());
  EXPECT_TRUE(back == original);
  convert(d.file("a.bin"), d.file("b.bin"));
  EXPECT_TRUE(read_bytes(d.file("b.bin")) == read_bytes(d.file("a.bin")));
}

TEST(RoundTrip, BinaryKeepsTheSensor) {
  TempDir d;
  write_bytes(d.file("a.txt"), "1.0 639 479 1\n");
  io::ReaderOptions o;
  o.sensor = SensorSize{640, 480};
  convert(d.file("a.txt"), d.file("a.bin"), o);
  const ReadResult r = read_all(d.file("a.bin"));
  EXPECT_EQ(r.sensor, (SensorSize{640, 480}));
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0], (Event{1'000'000, 639, 479, 1}));
}

TEST(RoundTrip, FailedWriteLeavesTheOldFile) {
  TempDir d;
  write_bytes(d.file("out.bin"), "old content");
  write_bytes(d.file("bad.txt"), "1.0 1 1 1\n1.1 1 1 1\n0.5 1 1 1\n");
  EXPECT_THROW(convert(d.file("bad.txt"), d.file("out.bin")), io::InputError);
  EXPECT_EQ(read_bytes(d.file("out.bin")), "old content");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(d.path())) ++files;
  EXPECT_EQ(files, 2u) << "temporary file left behind";
}

std::string binary_header(int w, int h, std::uint32_t flags = 0, std::int64_t t_base = 0) {
  std::string s(io::kBinaryMagic, 8);
  sample::put_le(s, static_cast<std::uint64_t>(w), 2);
  sample::put_le(s, static_cast<std::uint64_t>(h), 2);
  sample::put_le(s, flags, 4);
  sample::put_le(s, static_cast<std::uint64_t>(t_base), 8);
  return s;
}

TEST(BinaryReader, CorruptFiles) {
  TempDir d;
  auto check = [&](const std::string& name, const std::string& bytes, std::initializer_list<std::string> parts) {
    write_bytes(d.file(name), bytes);
    SCOPED_TRACE(name);
    try {
      auto r = io::open_binary_reader(d.file(name), {});
      EventBatch b;
      while (r->next_batch(b, 100)) {
      }
      ADD_FAILURE() << "no error";
    } catch (const io::InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(d.file(name) + ": ", 0), 0u) << msg;
      for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << p << " not in " << msg;
    }
  };
  check("short.bin", std::string(io::kBinaryMagic, 8) + "abc", {"byte 11", "truncated header"});
  check("magic.bin", "PLTRKEV2" + binary_header(346, 260).substr(8), {"byte 0", "bad magic"});
  check("size.bin", binary_header(0, 260), {"byte 8", "bad sensor size"});
  check("huge.bin", binary_header(65535, 65535), {"byte 8", "bad sensor size"});
  check("flags.bin", binary_header(346, 260, 7), {"byte 12", "unknown flags"});
  std::string rec = binary_header(346, 260);
  sample::put_le(rec, 5, 8);
  check("partial.bin", rec + "abc", {"byte 32", "truncated event record"});
  std::string outside = binary_header(346, 260);
  sample::put_le(outside, (std::uint64_t{400} << 40), 8);
  check("outside.bin", outside, {"byte 24", "outside the 346x260 sensor"});
  std::string back = binary_header(346, 260);
  sample::put_le(back, 10, 8);
  sample::put_le(back, 9, 8);
  check("back.bin", back, {"byte 32", "goes backwards"});
}

// A file of just its header holds no events (a recording stopped at once);
// also from a pipe. (Under UBSan: the empty body has no buffer to move.)
TEST(BinaryReader, HeaderOnlyHoldsNoEvents) {
  TempDir d;
  write_bytes(d.file("empty.bin"), binary_header(128, 128));
  auto r = io::open_binary_reader(d.file("empty.bin"), {});
  EventBatch b;
  EXPECT_FALSE(r->next_batch(b, 100));
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(r->sensor().width, 128);
}

// The reader keeps valid events in a fast loop and hands any other to the
// validator: invalid events scattered over several read buffers and
// batches must give the validator's result event by event (kept events,
// drop counts, and without drop_invalid the error at the first bad record).
TEST(BinaryReader, InvalidEventsAmongManyGiveTheValidatorsResult) {
  TempDir d;
  std::string file = binary_header(346, 260, 0, 1000);
  std::vector<Event> want;
  std::uint64_t outside = 0, backwards = 0, first_bad = 0;
  Micros t = 0, last_kept = -1;
  const int n = 200000;  // three read buffers of 64 Ki records
  for (int i = 0; i < n; ++i) {
    t += i % 3;
    std::uint64_t dt = static_cast<std::uint64_t>(t);
    std::uint64_t x = static_cast<std::uint64_t>(i % 346), y = static_cast<std::uint64_t>(i / 346 % 260);
    if (i % 1009 == 500) x = 346 + i % 7;            // outside, right of the sensor
    if (i % 1013 == 700) y = 260 + i % 5;            // outside, below it
    if (i % 997 == 300 && t > 5) dt = static_cast<std::uint64_t>(t - 5);  // back in time
    sample::put_le(file, dt | (x << 40) | (y << 52) | (std::uint64_t{static_cast<unsigned>(i) & 1} << 63), 8);
    const Micros et = 1000 + static_cast<Micros>(dt);
    const bool in = x < 346 && y < 260;
    const bool ordered = last_kept < 0 || et >= last_kept;
    if (in && ordered) {
      want.push_back(Event{et, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                           static_cast<std::uint8_t>(i & 1)});
      last_kept = et;
    } else {
      if (first_bad == 0) first_bad = io::kBinaryHeaderBytes + 8 * static_cast<std::uint64_t>(i);
      ++(in ? backwards : outside);
    }
  }
  ASSERT_GT(outside, 100u);
  ASSERT_GT(backwards, 100u);
  write_bytes(d.file("mixed.bin"), file);
  io::ReaderOptions o;
  o.drop_invalid = true;
  for (const std::size_t batch : {std::size_t{1000}, kDefaultReadChunk, std::size_t{1} << 20}) {
    const ReadResult r = read_all(d.file("mixed.bin"), o, batch);
    EXPECT_EQ(r.counts.dropped_outside, outside) << batch;
    EXPECT_EQ(r.counts.dropped_backwards, backwards) << batch;
    ASSERT_EQ(r.events.size(), want.size()) << batch;
    EXPECT_TRUE(r.events == want) << batch;
  }
  expect_read_error(d.file("mixed.bin"), {"byte " + std::to_string(first_bad) + ":"});
}

}  // namespace
}  // namespace pltrack::test
