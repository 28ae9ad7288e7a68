// The text reader: exact decimal seconds, comments, and every error naming
// the file and the line.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "io/text_format.hpp"
#include "tests/io/io_test_util.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::test {
namespace {

using io::parse_decimal_seconds;

TEST(DecimalSeconds, ExactMicroseconds) {
  EXPECT_EQ(parse_decimal_seconds("0"), 0);
  EXPECT_EQ(parse_decimal_seconds("123"), 123'000'000);
  EXPECT_EQ(parse_decimal_seconds("123."), 123'000'000);
  EXPECT_EQ(parse_decimal_seconds(".5"), 500'000);
  EXPECT_EQ(parse_decimal_seconds("1.000001"), 1'000'001);
  // 16 significant digits: a double would round this.
  EXPECT_EQ(parse_decimal_seconds("1744227144.732712"), 1'744'227'144'732'712);
  EXPECT_EQ(parse_decimal_seconds("1744227145.732708"), 1'744'227'145'732'708);
}

TEST(DecimalSeconds, NineDecimalsRoundHalfUp) {
  EXPECT_EQ(parse_decimal_seconds("2.097134001"), 2'097'134);
  EXPECT_EQ(parse_decimal_seconds("2.097134499"), 2'097'134);
  EXPECT_EQ(parse_decimal_seconds("2.097134500"), 2'097'135);  // half: up
  EXPECT_EQ(parse_decimal_seconds("2.097134999"), 2'097'135);
  EXPECT_EQ(parse_decimal_seconds("0.999999500"), 1'000'000);  // carries into the seconds
  EXPECT_EQ(parse_decimal_seconds("1744227144.7327125"), 1'744'227'144'732'713);
}

TEST(DecimalSeconds, RejectsAnythingElse) {
  for (const char* s : {"", ".", "-1", "+1", "1e3", "1.2.3", "0x10", "1,5", " 1", "nan", "1234567890123.0"}) {
    EXPECT_FALSE(parse_decimal_seconds(s).has_value()) << s;
  }
}

TEST(DecimalSeconds, FormatReadsBack) {
  for (Micros t : {Micros{0}, Micros{1}, Micros{999'999}, Micros{1'744'227'144'732'712}}) {
    EXPECT_EQ(parse_decimal_seconds(io::format_seconds(t)), t);
  }
}

TEST(TextReader, CommentsBlankLinesCrLfAndPolarities) {
  TempDir d;
  const std::string f = d.file("a.txt");
  write_bytes(f, "# t x y p\n\n   \n1.5 1 2 1\r\n  # indented comment\n1.500001\t3\t4\t-1\n1.6 5 6 0");
  const ReadResult r = read_all(f);
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.events[0], (Event{1'500'000, 1, 2, 1}));
  EXPECT_EQ(r.events[1], (Event{1'500'001, 3, 4, 0}));
  EXPECT_EQ(r.events[2], (Event{1'600'000, 5, 6, 0}));  // last line without '\n'
  EXPECT_EQ(r.format, io::Format::Text);
}

TEST(TextReader, ErrorsNameFileAndLine) {
  TempDir d;
  struct Case {
    const char* content;
    std::vector<std::string> parts;
  };
  const Case cases[] = {
      {"1.0 1 2 1\n1.1 1 2\n", {"line 2", "expected 4 fields"}},
      {"1.0 1 2 1 9\n", {"line 1", "expected 4 fields"}},
      {"# c\n1.0x 1 2 1\n", {"line 2", "bad timestamp"}},
      {"1.0 -1 2 1\n", {"line 1", "bad x coordinate"}},
      {"1.0 1 2 2\n", {"line 1", "bad polarity"}},
      {"1.0 1 2 1\n1.0 346 2 1\n", {"line 2", "outside the 346x260 sensor"}},
      {"1.0 1 260 1\n", {"line 1", "outside"}},
      {"1.0 1 2 1\n\n0.999999 1 2 1\n", {"line 3", "goes backwards"}},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string f = d.file("case" + std::to_string(i++) + ".txt");
    write_bytes(f, c.content);
    try {
      read_all(f);
      ADD_FAILURE() << "no error for: " << c.content;
    } catch (const io::InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(f + ": ", 0), 0u) << msg;
      for (const auto& p : c.parts) EXPECT_NE(msg.find(p), std::string::npos) << p << " not in " << msg;
    }
  }
}

TEST(TextReader, OverlongLineIsAnError) {
  TempDir d;
  const std::string f = d.file("long.txt");
  write_bytes(f, "1.0 1 2 1\n1.1 " + std::string(10000, '1') + " 2 1\n");
  expect_read_error(f, {"line 2", "longer than"});
}

TEST(TextReader, EmptyAndUnknownFiles) {
  TempDir d;
  write_bytes(d.file("empty.txt"), "");
  expect_read_error(d.file("empty.txt"), {"empty file"});
  write_bytes(d.file("garbage.dat"), std::string("\x01\x02\x03\xff garbage", 12));
  expect_read_error(d.file("garbage.dat"), {"byte 0", "unknown event file format"});
  expect_input_error([&] { read_all(d.file("missing.txt")); }, {d.file("missing.txt"), "cannot open"});
  expect_input_error([&] { read_all(d.path().string()); }, {d.path().string(), "is a folder"});
}

TEST(TextReader, AMalformedFirstLineIsReportedAsThatLine) {
  TempDir d;
  for (const std::string first : {"nan 1 1 1", "-0.5 1 1 1", "x y z p", "0.1 1 1"}) {
    write_bytes(d.file("bad.txt"), first + "\n0.2 1 1 1\n");
    expect_read_error(d.file("bad.txt"), {"line 1"});
  }
}

TEST(TextReader, DropInvalidCountsInsteadOfFailing) {
  TempDir d;
  const std::string f = d.file("drop.txt");
  write_bytes(f, "1.0 1 2 1\n1.1 400 2 1\n0.95 3 3 0\n1.2 4 4 1\n1.3 5 300 1\n");
  io::ReaderOptions o;
  o.drop_invalid = true;
  const ReadResult r = read_all(f, o);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[1], (Event{1'200'000, 4, 4, 1}));
  EXPECT_EQ(r.counts.dropped_outside, 2u);
  EXPECT_EQ(r.counts.dropped_backwards, 1u);
}

TEST(TextReader, AFileIsNotALiveStream) {
  // BatchSource::live: a backend that decodes ahead reads a live stream
  // (standard input) itself; a file it may read ahead.
  TempDir d;
  const std::string f = d.file("a.txt");
  write_bytes(f, "1.5 1 2 1\n");
  EXPECT_FALSE(io::open_events(f)->live());
}

TEST(TextReader, SensorOptionWidensTheCheck) {
  TempDir d;
  const std::string f = d.file("vga.txt");
  write_bytes(f, "1.0 639 479 1\n");
  expect_read_error(f, {"line 1", "outside"});
  io::ReaderOptions o;
  o.sensor = SensorSize{640, 480};
  EXPECT_EQ(read_all(f, o).events.size(), 1u);
}

// The reader's one-pass path for the common line must read exactly what the
// general parser reads. Random lines from field-like pieces (good ones and
// every kind of near miss) and random byte edits of good lines: wherever
// the fast path takes a line, the general parser reads the same event.
TEST(TextReader, FastPathReadsWhatTheGeneralParserReads) {
  const std::vector<std::string> times = {"0", "1.5", "0.000001", "12.", "3.1234565", "3.1234564999", "123456789012",
                                          "1234567890123", ".5", "1e3", "-1", "+1", "1.2.3", "0x1", "", "7.000000500",
                                          "99999999999999999999.5"};
  const std::vector<std::string> coords = {"0",  "12", "007", "345", "999999999", "9999999999", "-3", "+3", "1a", "", "3.0",
                                           "99999999999999999999999"};
  const std::vector<std::string> pols = {"0", "1", "-1", "2", "+1", "10", "-0", "", "1.0", "-"};
  const std::vector<std::string> seps = {" ", "\t", "  ", " \r ", "", ",", "\v"};
  const std::vector<std::string> tails = {"", " ", "\r", " \t\r", " #", " x", "\f"};
  std::mt19937 rng(20261224);
  const auto pick = [&](const std::vector<std::string>& v) { return v[rng() % v.size()]; };
  int fast = 0, general_only = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string line = (i % 7 == 0 ? pick(seps) : "") + pick(times) + pick(seps) + pick(coords) + pick(seps) +
                       pick(coords) + pick(seps) + pick(pols) + pick(tails);
    if (i % 3 == 0) {  // a good line with one byte changed
      line = "12.3456785 " + std::to_string(rng() % 400) + " " + std::to_string(rng() % 300) + " " + std::to_string(rng() % 2);
      line[rng() % line.size()] = "0123456789 .-\t\r#x"[rng() % 17];
    }
    const auto e = io::parse_plain_text_line(line);
    if (!e) {
      ++general_only;
      continue;
    }
    ++fast;
    const io::TextLine g = io::parse_text_line(line);
    ASSERT_EQ(g.kind, io::TextLine::Event) << "line \"" << line << "\": " << g.error;
    EXPECT_EQ(g.event.t, e->t) << line;
    EXPECT_EQ(g.event.x, e->x) << line;
    EXPECT_EQ(g.event.y, e->y) << line;
    EXPECT_EQ(g.event.p, e->p) << line;
  }
  // Both paths were exercised.
  EXPECT_GT(fast, 2000);
  EXPECT_GT(general_only, 2000);
  // The common forms take the fast path.
  for (const char* l : {"1.5 1 2 1", "0.000001\t3\t4\t-1", "1744227144.7327125 345 259 0\r", "5. 0 0 1  "}) {
    EXPECT_TRUE(io::parse_plain_text_line(l).has_value()) << l;
  }
}

}  // namespace
}  // namespace pltrack::test
