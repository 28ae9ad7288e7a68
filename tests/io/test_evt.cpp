// Prophesee RAW EVT 2.0 / 3.0: hand-made files decode to the events the
// format description says, and corrupt ones give errors at the right byte.
#include <gtest/gtest.h>

#include "io/evt2_format.hpp"
#include "io/evt3_format.hpp"
#include "io/prophesee_header.hpp"
#include "tests/io/io_test_util.hpp"
#include "tests/io/sample_files.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::test {
namespace {

using sample::Evt2;
using sample::Evt3;

std::string at(std::size_t offset) { return "byte " + std::to_string(offset); }

// ---------------- EVT 2.0 ----------------

TEST(Evt2, DecodesTimeCoordinatesPolarity) {
  TempDir d;
  Evt2 f;
  f.time_high(640).cd(641, 10, 20, 1).cd(700, 639, 479, 0).time_high(64 * 1000).cd(64 * 1000 + 63, 0, 0, 1);
  f.word(0xA0000001).word(0xE0000000).word(0xF0000000);  // trigger, others, continued: skipped
  write_bytes(d.file("a.raw"), f.bytes);
  const ReadResult r = read_all(d.file("a.raw"));
  EXPECT_EQ(r.format, io::Format::Evt2);
  EXPECT_EQ(r.sensor, (SensorSize{640, 480}));
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.events[0], (Event{641, 10, 20, 1}));
  EXPECT_EQ(r.events[1], (Event{640 + (700 & 63), 639, 479, 0}));
  EXPECT_EQ(r.events[2], (Event{64 * 1000 + 63, 0, 0, 1}));
}

TEST(Evt2, TimeWrapsAroundMonotonically) {
  TempDir d;
  const std::uint64_t top = (std::uint64_t{1} << 34) - 64;  // last time-high value
  Evt2 f;
  f.time_high(top).cd(top + 5, 1, 1, 1).time_high(0).cd(3, 2, 2, 0);
  write_bytes(d.file("wrap.raw"), f.bytes);
  const ReadResult r = read_all(d.file("wrap.raw"));
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].t, static_cast<Micros>(top + 5));
  EXPECT_EQ(r.events[1].t, static_cast<Micros>((std::uint64_t{1} << 34) + 3));
}

TEST(Evt2, SensorFromHeaderVariants) {
  TempDir d;
  struct Case {
    std::string header;
    SensorSize want;
  };
  const Case cases[] = {
      {"% evt 2.0\n% geometry 320x240\n", {320, 240}},
      {"% format EVT2;height=480;width=640\n", {640, 480}},
      {"% date x\n% plugin_name hal_plugin_gen3_fx3\n% evt 2.0\n", {640, 480}},
      {"% evt 2.0\n% plugin_name hal_plugin_gen41_evk3\n% end\n", {1280, 720}},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string p = d.file("h" + std::to_string(i++) + ".raw");
    write_bytes(p, Evt2(c.header).time_high(64).cd(65, 1, 2, 1).bytes);
    const ReadResult r = read_all(p);
    EXPECT_EQ(r.sensor, c.want) << c.header;
    EXPECT_EQ(r.events.size(), 1u);
  }
}

TEST(Evt2, NoSensorSizeNeedsTheOption) {
  TempDir d;
  const std::string p = d.file("nosize.raw");
  write_bytes(p, Evt2("% evt 2.0\n% serial_number 1\n").time_high(64).cd(65, 100, 50, 1).bytes);
  expect_read_error(p, {"byte 0", "no sensor size", "--sensor"});
  io::ReaderOptions o;
  o.sensor = SensorSize{128, 128};
  EXPECT_EQ(read_all(p, o).events.size(), 1u);
}

TEST(Evt2, CorruptFiles) {
  TempDir d;
  const std::string h = "% evt 2.0\n% geometry 640x480\n";
  const std::size_t base = h.size();
  auto file = [&](const std::string& name, const std::string& bytes) {
    write_bytes(d.file(name), bytes);
    return d.file(name);
  };
  expect_read_error(file("trunc.raw", Evt2(h).time_high(64).cd(65, 1, 1, 1).bytes + "ab"),
                    {at(base + 8), "truncated 32-bit event word"});
  expect_read_error(file("reserved.raw", Evt2(h).time_high(64).word(0x30000000).bytes),
                    {at(base + 4), "reserved EVT 2.0 word type 0x3"});
  expect_read_error(file("untimed.raw", Evt2(h).cd(1, 1, 1, 1).bytes), {at(base), "before the first EVT_TIME_HIGH"});
  expect_read_error(file("outside.raw", Evt2(h).time_high(64).cd(64, 640, 1, 1).bytes),
                    {at(base + 4), "outside the 640x480 sensor"});
  expect_read_error(file("back.raw", Evt2(h).time_high(6400).cd(6401, 1, 1, 1).time_high(6336).cd(6336, 1, 1, 1).bytes),
                    {at(base + 12), "goes backwards"});
  expect_read_error(file("evt21.raw", "% evt 2.1\n" + std::string(8, '\0')), {"byte 0", "unsupported", "2.1"});
  expect_read_error(file("evt21b.raw", "% format EVT21;width=640;height=480\n"), {"byte 0", "unsupported", "EVT21"});
  expect_read_error(file("nover.raw", "% date today\n% geometry 640x480\n" + std::string(8, '\0')),
                    {"byte 0", "without an EVT 2.0 / 3.0 version"});
  expect_read_error(file("geom.raw", "% evt 2.0\n% geometry 640by480\n"), {"byte 10", "bad geometry"});
  expect_read_error(file("geom2.raw", "% evt 2.0\n% geometry 4096x480\n"), {"byte 0", "outside 1..2048"});
  std::string long_header = "% evt 2.0\n";
  while (long_header.size() <= io::kPropheseeMaxHeaderBytes) long_header += "% comment " + std::string(100, 'x') + "\n";
  expect_read_error(file("long.raw", long_header), {"header longer than"});
}

TEST(Evt2, DropInvalidCountsEachKind) {
  TempDir d;
  Evt2 f;
  f.cd(1, 1, 1, 1).time_high(640).cd(641, 1, 1, 1).cd(641, 700, 1, 1).time_high(576).cd(577, 2, 2, 0);
  f.time_high(704).cd(705, 3, 3, 1);
  write_bytes(d.file("drop.raw"), f.bytes);
  io::ReaderOptions o;
  o.drop_invalid = true;
  const ReadResult r = read_all(d.file("drop.raw"), o);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[1], (Event{705, 3, 3, 1}));
  EXPECT_EQ(r.counts.dropped_incomplete, 1u);
  EXPECT_EQ(r.counts.dropped_outside, 1u);
  EXPECT_EQ(r.counts.dropped_backwards, 1u);
}

// ---------------- EVT 3.0 ----------------

TEST(Evt3, DecodesSingleAndVectorEvents) {
  TempDir d;
  Evt3 f;
  f.time(0x123456).addr_y(7).addr_x(100, 1);
  f.base_x(200, 0).vect12(0b1000'0000'0101).vect8(0b1000'0001);  // 200, 202, 211; then 212, 219
  f.time_low(0x457).addr_y(719).addr_x(1279, 0);
  f.word(0x7000).word(0xA001).word(0xE000).word(0xF000);  // continued, trigger, others: skipped
  write_bytes(d.file("a.raw"), f.bytes);
  const std::vector<Event> want = {
      {0x123456, 100, 7, 1}, {0x123456, 200, 7, 0}, {0x123456, 202, 7, 0}, {0x123456, 211, 7, 0},
      {0x123456, 212, 7, 0}, {0x123456, 219, 7, 0}, {0x123457, 1279, 719, 0},
  };
  for (std::size_t batch : {std::size_t{1}, std::size_t{2}, std::size_t{5}, std::size_t{1000}}) {
    const ReadResult r = read_all(d.file("a.raw"), {}, batch);
    EXPECT_EQ(r.format, io::Format::Evt3);
    EXPECT_EQ(r.sensor, (SensorSize{1280, 720}));
    EXPECT_TRUE(r.events == want) << "batch " << batch;
  }
}

TEST(Evt3, TimeWrapsAroundMonotonically) {
  TempDir d;
  Evt3 f;
  f.time(0xFFFFF0).addr_y(1).addr_x(1, 1).time(0x000010).addr_x(2, 1);
  write_bytes(d.file("wrap.raw"), f.bytes);
  const ReadResult r = read_all(d.file("wrap.raw"));
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].t, 0xFFFFF0);
  EXPECT_EQ(r.events[1].t, (Micros{1} << 24) + 0x10);
}

TEST(Evt3, CorruptFiles) {
  TempDir d;
  const std::string h = "% evt 3.0\n% geometry 1280x720\n";
  const std::size_t base = h.size();
  auto file = [&](const std::string& name, const std::string& bytes) {
    write_bytes(d.file(name), bytes);
    return d.file(name);
  };
  // word k of the data is at base + 2k
  expect_read_error(file("nobase.raw", Evt3(h).time(100).addr_y(1).vect12(0x3).bytes),
                    {at(base + 6), "without a VECT_BASE_X"});
  expect_read_error(file("norow.raw", Evt3(h).time(100).addr_x(1, 1).bytes), {at(base + 4), "before the first EVT_ADDR_Y"});
  expect_read_error(file("notime.raw", Evt3(h).addr_y(1).addr_x(1, 1).bytes), {at(base + 2), "before the first EVT_TIME_HIGH"});
  expect_read_error(file("odd.raw", Evt3(h).time(100).bytes + "x"), {at(base + 4), "truncated 16-bit event word"});
  expect_read_error(file("reserved.raw", Evt3(h).time(100).word(0x1000).bytes), {at(base + 4), "reserved EVT 3.0 word type 0x1"});
  expect_read_error(file("outside.raw", Evt3(h).time(100).addr_y(1).base_x(1275, 1).vect8(0x80).bytes),
                    {at(base + 8), "(1282, 1) is outside the 1280x720 sensor"});
  expect_read_error(file("rowout.raw", Evt3(h).time(100).addr_y(720).addr_x(1, 1).bytes), {at(base + 6), "outside"});
  expect_read_error(file("back.raw", Evt3(h).time(5000).addr_y(1).addr_x(1, 1).time_low(10).addr_x(1, 1).bytes),
                    {at(base + 10), "goes backwards"});
  expect_input_error([&] { io::open_evt3_reader(file("not3.raw", "% evt 2.0\n% geometry 640x480\n"), {}); },
                     {"not an EVT 3.0 file"});
  // Reading an EVT 3.0 file with the EVT 2.0 reader is refused, not misread.
  expect_input_error([&] { io::open_evt2_reader(d.file("nobase.raw"), {}); }, {"not an EVT 2.0 file"});
}

TEST(Evt3, GarbageAfterTheHeaderIsAnErrorNotACrash) {
  TempDir d;
  std::string g = "% evt 3.0\n% geometry 640x480\n";
  std::uint32_t s = 12345;
  for (int i = 0; i < 4096; ++i) {
    s = s * 1103515245u + 12345u;
    g += static_cast<char>(s >> 24);
  }
  write_bytes(d.file("g.raw"), g);
  EXPECT_THROW(read_all(d.file("g.raw")), io::InputError);
  io::ReaderOptions o;
  o.drop_invalid = true;
  // With drop_invalid, garbage may decode, but only to valid events or to a reserved-word error.
  try {
    const ReadResult r = read_all(d.file("g.raw"), o);
    for (std::size_t i = 0; i < r.events.size(); ++i) {
      EXPECT_LT(r.events[i].x, 640);
      EXPECT_LT(r.events[i].y, 480);
      if (i > 0) {
        EXPECT_GE(r.events[i].t, r.events[i - 1].t);
      }
    }
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("reserved EVT 3.0 word"), std::string::npos) << e.what();
  }
}

TEST(Evt3, DropInvalidCountsIncompleteEvents) {
  TempDir d;
  Evt3 f;
  f.addr_y(1).addr_x(1, 1)                          // no time yet
      .time(100).vect12(0xFFF)                      // no row yet (and no base)
      .addr_y(2).vect8(0x0F)                        // no base: 4 events
      .base_x(10, 1).vect8(0x01);                   // fine
  write_bytes(d.file("d.raw"), f.bytes);
  io::ReaderOptions o;
  o.drop_invalid = true;
  const ReadResult r = read_all(d.file("d.raw"), o);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0], (Event{100, 10, 2, 1}));
  EXPECT_EQ(r.counts.dropped_incomplete, 1u + 12u + 4u);
}

// ---------------- time words (ReaderOptions::time_markers) ----------------

// What a reader hands out: the events, and the latest time a time word gave.
struct Marked {
  std::vector<Event> events;
  Micros floor = kNever;
  std::size_t batches = 0, time_only = 0;
};
Marked read_marked(const std::string& path, bool markers) {
  io::ReaderOptions o;
  o.time_markers = markers;
  auto r = io::open_events(path, o);
  Marked m;
  EventBatch b;
  while (r->next_batch(b, 1 << 16)) {
    ++m.batches;
    if (b.empty()) ++m.time_only;
    for (std::size_t i = 0; i < b.size(); ++i) m.events.push_back(b[i]);
    if (b.time_floor != kNever) {
      EXPECT_GE(b.time_floor, m.floor) << "a stream's time does not go back";
      m.floor = b.time_floor;
    }
  }
  return m;
}

TEST(TimeMarkers, Evt2TimeHighWordsGiveTheStreamsTime) {
  TempDir d;
  Evt2 f;
  f.time_high(0).cd(10, 1, 2, 1).cd(20, 3, 4, 0);
  for (std::uint64_t t = 64; t <= 6400; t += 64) f.time_high(t);  // a still scene: time words only
  write_bytes(d.file("a.raw"), f.bytes);
  const Marked on = read_marked(d.file("a.raw"), true);
  ASSERT_EQ(on.events.size(), 2u);
  EXPECT_EQ(on.floor, 6400);
  const Marked off = read_marked(d.file("a.raw"), false);
  EXPECT_EQ(off.events, on.events);
  EXPECT_EQ(off.floor, kNever) << "without the option no batch carries a time";
  EXPECT_EQ(off.time_only, 0u);
}

TEST(TimeMarkers, Evt3TimeWordsGiveTheStreamsTime) {
  TempDir d;
  Evt3 f;
  // Time high words only (4096 us steps): time low words may step back.
  f.time(5000).addr_y(3).addr_x(5, 1).time(9000).time_low(0x320).time_high(9000 >> 12);
  write_bytes(d.file("a.raw"), f.bytes);
  const Marked on = read_marked(d.file("a.raw"), true);
  ASSERT_EQ(on.events.size(), 1u);
  EXPECT_EQ(on.events[0], (Event{5000, 5, 3, 1}));
  EXPECT_EQ(on.floor, 8192);
  EXPECT_EQ(read_marked(d.file("a.raw"), false).floor, kNever);
}

// With time words deciding ticks, an event before the stream's time is
// going backwards (it would come after ticks already run); without them the
// same event is only compared with the event before it.
TEST(TimeMarkers, AnEventBeforeTheStreamsTimeGoesBackwards) {
  TempDir d;
  Evt2 f;
  f.time_high(0).cd(10, 1, 2, 1).time_high(6400).time_high(3200);
  const std::size_t event_at = f.bytes.size();
  f.cd(3210, 1, 2, 1);
  write_bytes(d.file("a.raw"), f.bytes);
  io::ReaderOptions on;
  on.time_markers = true;
  expect_read_error(d.file("a.raw"), {"goes backwards", at(event_at)}, on);
  EXPECT_EQ(read_all(d.file("a.raw")).events.size(), 2u);
  on.drop_invalid = true;
  const ReadResult dropped = read_all(d.file("a.raw"), on);
  EXPECT_EQ(dropped.events.size(), 1u);
  EXPECT_EQ(dropped.counts.dropped_backwards, 1u);

  Evt3 g;
  g.time(9000).time_high(1).time_low(500).addr_y(3);  // 4596 us: before 8192
  const std::size_t g_event_at = g.bytes.size();
  g.addr_x(6, 0);
  write_bytes(d.file("b.raw"), g.bytes);
  on.drop_invalid = false;
  expect_read_error(d.file("b.raw"), {"goes backwards", at(g_event_at)}, on);
}

}  // namespace
}  // namespace pltrack::test
