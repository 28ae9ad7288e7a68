// Every reader against the figures of an independent decoder
// (../shared/data/README.md): events, on, sum x, sum y, sensor and format.
#include <gtest/gtest.h>

#include "tests/io/io_test_util.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::test {
namespace {

struct SharedFile {
  const char* name;
  io::Format format;
  SensorSize sensor;  // from the header, or the --sensor a text file needs
  bool needs_sensor;
  Figures want;
};

// The README's table.
const SharedFile kFiles[] = {
    {"davis346_apriltag.txt", io::Format::Text, {346, 260}, false, {571266, 211043, 118469679, 78763572}},
    {"ecd/shapes_rotation.txt", io::Format::Text, {240, 180}, true, {20000, 8560, 2415079, 2219157}},
    {"ecd/slider_depth.txt", io::Format::Text, {240, 180}, true, {50000, 21147, 5741863, 5095686}},
    {"ecd/dynamic_rotation.txt", io::Format::Text, {240, 180}, true, {30000, 12912, 3979261, 3502454}},
    {"ecd/boxes_rotation.txt", io::Format::Text, {240, 180}, true, {30000, 13540, 3945726, 2879457}},
    {"gen4_street_evt3.raw", io::Format::Evt3, {1280, 720}, false, {219596, 115532, 159113225, 85638051}},
    {"vga_evt2.raw", io::Format::Evt2, {640, 480}, false, {521252, 185861, 128979953, 216346680}},
    {"davis346_road.aedat4", io::Format::Aedat4, {346, 260}, false, {6676, 3563, 721626, 1424056}},
};

void PrintTo(const SharedFile& f, std::ostream* os) { *os << f.name; }

class SharedData : public ::testing::TestWithParam<SharedFile> {};

TEST_P(SharedData, ReproducesReadmeFigures) {
  const SharedFile& f = GetParam();
  PLTRACK_REQUIRE_DATA(f.name);
  io::ReaderOptions o;
  if (f.needs_sensor) o.sensor = f.sensor;
  EXPECT_EQ(io::detect_format(data_file(f.name)), f.format);
  const ReadResult r = read_all(data_file(f.name), o);
  EXPECT_EQ(r.format, f.format);
  EXPECT_EQ(r.sensor, f.sensor);
  EXPECT_EQ(figures(r.events), f.want);
  EXPECT_EQ(r.counts.dropped_outside + r.counts.dropped_backwards + r.counts.dropped_incomplete, 0u);
  for (std::size_t i = 1; i < r.events.size(); ++i) ASSERT_GE(r.events[i].t, r.events[i - 1].t) << "event " << i;
}

TEST_P(SharedData, SmallBatchesGiveTheSameEvents) {
  const SharedFile& f = GetParam();
  PLTRACK_REQUIRE_DATA(f.name);
  io::ReaderOptions o;
  if (f.needs_sensor) o.sensor = f.sensor;
  const ReadResult big = read_all(data_file(f.name), o);
  const ReadResult small = read_all(data_file(f.name), o, 7);  // splits vectors and packets
  ASSERT_EQ(big.events.size(), small.events.size());
  EXPECT_TRUE(big.events == small.events);
}

INSTANTIATE_TEST_SUITE_P(Readme, SharedData, ::testing::ValuesIn(kFiles), [](const auto& info) {
  std::string n = info.param.name;
  for (char& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return n;
});

TEST(SharedDataTimes, Evt2TimesMatchTheReadme) {
  PLTRACK_REQUIRE_DATA("vga_evt2.raw");
  const ReadResult r = read_all(data_file("vga_evt2.raw"));
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.front().t, 913716224);
  EXPECT_EQ(r.events.back().t, 913812095);
}

TEST(SharedDataTimes, AprilTagAbsoluteTimesAreExact) {
  PLTRACK_REQUIRE_DATA("davis346_apriltag.txt");
  // First line of the file: "1744227144.732712 219 244 0" (16 significant digits).
  auto r = io::open_events(data_file("davis346_apriltag.txt"));
  EventBatch b;
  ASSERT_TRUE(r->next_batch(b, 1));
  EXPECT_EQ(b.t[0], 1744227144732712);
}

}  // namespace
}  // namespace pltrack::test
