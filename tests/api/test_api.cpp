// The public C++ API as a program embedding pltrack uses it (only
// <pltrack/pltrack.hpp> and libpltrack): the CLI's rows and labels, from a
// file and from pushed events; errors that name the position and leave the
// tracker as it was.
#include <pltrack/pltrack.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "tests/support/cli.hpp"

namespace {

using namespace pltrack::api;

std::string flight(const pltrack::test::TempDir& d) {
  const std::string f = d.file("flight.bin");
  const auto r = pltrack::test::run_cli("simulate powerline-flight --duration 2 --quiet --out " + f, d);
  EXPECT_EQ(r.code, 0) << r.err;
  return f;
}

// The events of a .bin file, through the CLI's text conversion (this test
// sees only the public API: no reader of its own).
std::vector<Event> events_of(const std::string& bin, const pltrack::test::TempDir& d) {
  const std::string txt = d.file("events.txt");
  EXPECT_EQ(pltrack::test::run_cli("convert " + bin + " " + txt + " --quiet", d).code, 0);
  std::vector<Event> out;
  FILE* f = std::fopen(txt.c_str(), "r");
  double t = 0;
  unsigned x = 0, y = 0, p = 0;
  while (f && std::fscanf(f, "%lf %u %u %u", &t, &x, &y, &p) == 4) {
    out.push_back({static_cast<std::int64_t>(t * 1e6 + 0.5), static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                   static_cast<std::uint8_t>(p)});
  }
  if (f) std::fclose(f);
  return out;
}

TEST(Api, TrackFileGivesTheClisRowsAndLabels) {
  pltrack::test::TempDir d;
  const std::string f = flight(d);
  ASSERT_EQ(pltrack::test::run_cli("track " + f + " --quiet --tracks " + d.file("t.csv") + " --labels " + d.file("l.csv"), d).code, 0);
  std::string rows = track_csv_header();
  std::vector<Label> labels;
  const Summary s = track_file(f, Options{}, [&](const TrackRow& r) { rows += track_csv(r); }, &labels);
  EXPECT_EQ(rows, pltrack::test::read_file(d.file("t.csv")));
  EXPECT_EQ(s.events, labels.size());
  EXPECT_GT(s.lines_with_id, 0u);
  EXPECT_NE(s.json.find("\"events\": " + std::to_string(s.events)), std::string::npos);
  const std::string csv = pltrack::test::read_file(d.file("l.csv"));
  std::size_t lines = 0;
  for (const char c : csv) lines += c == '\n';
  EXPECT_EQ(lines, labels.size() + 1) << "one label per event, as the CLI's labels file";
  std::size_t on_lines = 0;
  for (const Label l : labels) on_lines += l == Label::Line;
  EXPECT_GT(on_lines, 0u);
}

TEST(Api, PushedEventsGiveTheFilesRowsWhateverTheBatches) {
  pltrack::test::TempDir d;
  const std::string f = flight(d);
  std::string from_file = track_csv_header();
  track_file(f, Options{}, [&](const TrackRow& r) { from_file += track_csv(r); });
  const std::vector<Event> ev = events_of(f, d);
  ASSERT_GT(ev.size(), 1000u);
  for (const char* backend : {"reference", "tbb"}) {
    Options o;
    o.backend = backend;
    Tracker t({346, 260}, o);
    std::string pushed = track_csv_header();
    t.on_track([&](const TrackRow& r) { pushed += track_csv(r); });
    for (std::size_t i = 0, n = 1; i < ev.size(); i += n, n = n * 3 % 10007 + 1) {
      t.push(ev.data() + i, std::min(n, ev.size() - i));
    }
    const Summary s = t.finish();
    EXPECT_EQ(pushed, from_file) << backend;
    EXPECT_EQ(s.backend, backend);
    EXPECT_EQ(s.events, ev.size());
  }
  // Separate arrays.
  std::vector<std::int64_t> ts;
  std::vector<std::uint16_t> xs, ys;
  std::vector<std::uint8_t> ps;
  for (const Event& e : ev) {
    ts.push_back(e.t);
    xs.push_back(e.x);
    ys.push_back(e.y);
    ps.push_back(e.p);
  }
  Tracker t({346, 260});
  std::string pushed = track_csv_header();
  t.on_track([&](const TrackRow& r) { pushed += track_csv(r); });
  t.push(ts.data(), xs.data(), ys.data(), ps.data(), ts.size());
  t.finish();
  EXPECT_EQ(pushed, from_file);
}

TEST(Api, ABadEventNamesItsIndexAndLeavesTheTrackerAsItWas) {
  pltrack::test::TempDir d;
  const std::vector<Event> ev = events_of(flight(d), d);
  Options o;
  o.labels = true;
  Tracker clean({346, 260}, o), spoiled({346, 260}, o);
  std::string a, b;
  clean.on_track([&](const TrackRow& r) { a += track_csv(r); });
  spoiled.on_track([&](const TrackRow& r) { b += track_csv(r); });
  const std::size_t half = ev.size() / 2;
  clean.push(ev.data(), half);
  spoiled.push(ev.data(), half);
  std::vector<Event> bad(ev.begin() + static_cast<std::ptrdiff_t>(half), ev.begin() + static_cast<std::ptrdiff_t>(half + 100));
  bad[50].x = 400;  // outside the 346x260 sensor
  try {
    spoiled.push(bad);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("events: event " + std::to_string(half + 50) + ": event at (400, "), std::string::npos)
        << e.what();
  }
  bad[50] = ev[half + 50];
  bad[70].t = bad[69].t - 1;  // back in time
  EXPECT_THROW(spoiled.push(bad), Error);
  bad[70] = ev[half + 70];
  bad[10].p = 2;
  EXPECT_THROW(spoiled.push(bad), Error);
  // Nothing of the failed calls was tracked: the rest gives the clean run's rows and labels.
  clean.push(ev.data() + half, ev.size() - half);
  spoiled.push(ev.data() + half, ev.size() - half);
  clean.finish();
  spoiled.finish();
  EXPECT_EQ(b, a);
  EXPECT_EQ(spoiled.labels().size(), ev.size());
  EXPECT_TRUE(spoiled.labels() == clean.labels());
}

TEST(Api, BadOptionsAndFilesAreErrors) {
  Options o;
  o.params = {{"nope", "1"}};
  EXPECT_THROW(Tracker({346, 260}, o), Error);
  o.params = {{"line_add_distance_px", "-1"}};
  EXPECT_THROW(Tracker({346, 260}, o), Error);
  o = Options{};
  o.backend = "nope";
  EXPECT_THROW(Tracker({346, 260}, o), Error);
  o = Options{};
  o.preset = "nope";
  EXPECT_THROW(Tracker({346, 260}, o), Error);
  try {
    track_file("/nonexistent.raw", Options{}, {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent.raw"), std::string::npos) << e.what();
  }
  Tracker t({346, 260});
  t.finish();
  EXPECT_THROW(t.push(std::vector<Event>{{1, 1, 1, 1}}), Error) << "after finish";
  EXPECT_FALSE(version().empty());
}

}  // namespace

// ROS event messages decoded through the API, then tracked: the rows of the
// bag that holds those messages, as `pltrack track` reads it.
#include "tests/io/bag_writer.hpp"

namespace {

TEST(Api, RosMessagesDecodeAsTheBagReaderDoes) {
  pltrack::test::TempDir d;
  const std::vector<Event> ev = events_of(flight(d), d);
  const std::vector<std::string> types = {"dvs_msgs/EventArray", "prophesee_event_msgs/EventArray"};
  for (const std::string& type : types) {
    SCOPED_TRACE(type);
    pltrack::test::BagWriter w("lz4", 64 * 1024);
    w.connection(0, "/cam/events", type);
    std::vector<std::string> msgs;
    for (std::size_t i = 0; i < ev.size(); i += 777) {
      std::vector<pltrack::Event> part;
      for (std::size_t k = i; k < std::min(ev.size(), i + 777); ++k) part.push_back({ev[k].t, ev[k].x, ev[k].y, ev[k].p});
      msgs.push_back(pltrack::test::event_array_msg(346, 260, part));
      w.message(0, 0, msgs.back());
    }
    const std::string bag = d.file("a.bag");
    pltrack::test::write_file(bag, w.finish());
    std::string from_bag = track_csv_header();
    track_file(bag, Options{}, [&](const TrackRow& r) { from_bag += track_csv(r); });

    ASSERT_TRUE(RosEventDecoder::supports(type));
    RosEventDecoder dec(type, "/cam/events");
    std::vector<Event> decoded;
    Tracker t({346, 260});
    std::string live = track_csv_header();
    t.on_track([&](const TrackRow& r) { live += track_csv(r); });
    for (const std::string& m : msgs) {
      decoded.clear();
      dec.decode(reinterpret_cast<const std::uint8_t*>(m.data()), m.size(), decoded);
      t.push(decoded);
    }
    t.finish();
    EXPECT_TRUE(dec.has_sensor());
    EXPECT_EQ(dec.sensor().width, 346);
    EXPECT_EQ(live, from_bag);
    EXPECT_GT(live.size(), 1000u);
  }
  EXPECT_FALSE(RosEventDecoder::supports("sensor_msgs/Imu"));
  EXPECT_THROW(RosEventDecoder("sensor_msgs/Imu", "/imu"), Error);
  RosEventDecoder dec("dvs_msgs/EventArray", "/cam/events");
  std::vector<Event> out;
  const std::string cut = pltrack::test::event_array_msg(346, 260, {{1, 1, 1, 1}, {2, 2, 2, 0}}).substr(0, 30);
  try {
    dec.decode(reinterpret_cast<const std::uint8_t*>(cut.data()), cut.size(), out);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/cam/events: message 0, byte "), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {

TEST(Api, RecordingTicksAndParameterNames) {
  pltrack::test::TempDir d;
  const std::string f = flight(d);
  Recording rec(f);
  EXPECT_EQ(rec.format(), "binary");
  EXPECT_EQ(rec.sensor().width, 346);
  std::vector<Event> batch, all;
  while (rec.next(batch, 10000)) all.insert(all.end(), batch.begin(), batch.end());
  Tracker t(rec.sensor());
  std::vector<std::int64_t> ticks;
  std::size_t rows = 0;
  t.on_track([&](const TrackRow& r) {
    ++rows;
    EXPECT_TRUE(ticks.empty() || r.t_us > ticks.back()) << "a tick's rows come before the tick is closed";
  });
  t.on_tick([&](std::int64_t us) { ticks.push_back(us); });
  t.push(all);
  const Summary s = t.finish();
  EXPECT_EQ(s.events, all.size());
  EXPECT_EQ(rows, s.track_rows);
  const auto at = s.json.find("\"check_ticks\": ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(ticks.size(), std::stoull(s.json.substr(at + 15))) << "one call per check tick, with rows or without";
  for (std::size_t i = 1; i < ticks.size(); ++i) EXPECT_EQ(ticks[i] - ticks[i - 1], 20000);
  const std::vector<std::string> names = parameter_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "line_add_distance_px"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "id_handover"), names.end());
  EXPECT_THROW(Recording("/nonexistent.bin"), Error);
}

}  // namespace
