// The tracker sees the same events whatever the file format: identical
// tracks and labels from a recording and its conversions.
#include <gtest/gtest.h>

#include <algorithm>

#include "io/convert.hpp"
#include "tests/io/io_test_util.hpp"
#include "pipeline/track_run.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::test {
namespace {

void convert(const std::string& in, const std::string& out, const io::ReaderOptions& o = {}) {
  io::convert_events(in, out, o, 4096);
}

struct TrackOutput {
  std::string tracks, labels;
  std::uint64_t events = 0;
};

TrackOutput track(const std::string& input, const TempDir& d, const std::string& tag, const Params& params,
                  const io::ReaderOptions& reader = {}) {
  TrackOptions o;
  o.input = input;
  o.reader = reader;
  o.params = params;
  o.tracks_path = d.file(tag + ".tracks.csv");
  o.labels_path = d.file(tag + ".labels.csv");
  const TrackFigures f = run_track(o);
  return {read_bytes(o.tracks_path), read_bytes(o.labels_path), f.events};
}

TEST(CrossFormat, AprilTagTextAndBinaryGiveIdenticalTracks) {
  PLTRACK_REQUIRE_DATA("davis346_apriltag.txt");
  TempDir d;
  convert(data_file("davis346_apriltag.txt"), d.file("a.bin"));
  const Params p;
  const TrackOutput text = track(data_file("davis346_apriltag.txt"), d, "text", p);
  const TrackOutput bin = track(d.file("a.bin"), d, "bin", p);
  EXPECT_EQ(text.events, 571266u);
  // The run finds lines (otherwise the comparison would prove nothing).
  EXPECT_GT(std::count(text.tracks.begin(), text.tracks.end(), '\n'), 10);
  EXPECT_TRUE(text.tracks == bin.tracks);
  EXPECT_TRUE(text.labels == bin.labels);
}

TEST(CrossFormat, Evt2AndItsConversionsGiveIdenticalTracks) {
  PLTRACK_REQUIRE_DATA("vga_evt2.raw");
  TempDir d;
  convert(data_file("vga_evt2.raw"), d.file("v.bin"));
  convert(data_file("vga_evt2.raw"), d.file("v.txt"));
  Params p;
  // A 96 ms recording: report initializing lines on a fine grid so there is something to compare.
  set_param(p, "output_initializing", "true");
  set_param(p, "check_interval_us", "5000");
  const TrackOutput raw = track(data_file("vga_evt2.raw"), d, "raw", p);
  const TrackOutput bin = track(d.file("v.bin"), d, "bin", p);
  io::ReaderOptions vga;
  vga.sensor = SensorSize{640, 480};  // a text file does not carry its sensor
  const TrackOutput txt = track(d.file("v.txt"), d, "txt", p, vga);
  EXPECT_EQ(raw.events, 521252u);
  EXPECT_GT(std::count(raw.tracks.begin(), raw.tracks.end(), '\n'), 10);
  EXPECT_TRUE(raw.tracks == bin.tracks);
  EXPECT_TRUE(raw.tracks == txt.tracks);
  EXPECT_TRUE(raw.labels == bin.labels);
  EXPECT_TRUE(raw.labels == txt.labels);
}

TEST(CrossFormat, CameraFormatsConvertLosslessly) {
  for (const char* name : {"gen4_street_evt3.raw", "davis346_road.aedat4", "vga_evt2.raw"}) {
    SCOPED_TRACE(name);
    if (!have_data(name)) GTEST_SKIP() << name << " not found under " << data_dir();
    TempDir d;
    convert(data_file(name), d.file("c.bin"));
    const ReadResult orig = read_all(data_file(name));
    const ReadResult bin = read_all(d.file("c.bin"));
    EXPECT_EQ(bin.sensor, orig.sensor);
    EXPECT_TRUE(bin.events == orig.events);
  }
}

}  // namespace
}  // namespace pltrack::test
