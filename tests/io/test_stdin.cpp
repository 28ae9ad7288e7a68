// Live input: `pltrack track -` reads any format from a pipe and gives the
// same tracks as the file; `--tracks -` writes rows while input still comes.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <thread>

#include "pipeline/backends.hpp"
#include "tests/io/bag_writer.hpp"
#include "tests/io/io_test_util.hpp"
#include "tests/io/sample_files.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::test {
namespace {

struct ShellRun {
  int rc = -1;
  std::string out, err;
};

// Runs a bash script in which $P is the binary under test.
ShellRun sh(const TempDir& d, const std::string& line) {
  write_bytes(d.file("run.sh"), "P='" + std::string(PLTRACK_BINARY) + "'\n" + line + "\n");
  const std::string cmd = "bash '" + d.file("run.sh") + "' >'" + d.file("stdout") + "' 2>'" + d.file("stderr") + "'";
  const int status = std::system(cmd.c_str());
  ShellRun r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_bytes(d.file("stdout"));
  r.err = read_bytes(d.file("stderr"));
  return r;
}

std::string q(const std::string& s) { return "'" + s + "'"; }

// The summary without the members that differ between a file and a pipe:
// the input's name, the timing (wall, rate, delays) and the figures of a
// backend that count its work per microbatch (a pipe cuts the stream where
// the bytes arrive) or follow the machine's load (tbb_solo_batches). No std::regex: GCC 12 warns inside it under ASan.
std::string comparable(std::string s) {
  for (const char* key : {"input", "wall_s", "events_per_s", "delay_chunks", "delay_median_ms", "delay_p99_ms",
                          "tbb_grid_builds", "tbb_match_chunks", "tbb_new_object_tests", "tbb_handoffs",
                          "tbb_trickle_batches", "tbb_solo_batches"}) {
    std::string member = "\"";  // built piecewise: GCC 12 -Wrestrict false positive on "x" + string + "y"
    member += key;
    member += "\": ";
    const auto at = s.find(member);
    if (at == std::string::npos) continue;
    auto end = s.find(", \"", at);
    end = end == std::string::npos ? s.rfind('}') : end + 2;
    s.erase(at, end - at);
  }
  return s;
}

struct Input {
  std::string file;  // under the shared data, or a bag made here
  std::string options;
};

// Every reader, from a pipe: the same tracks, labels and summary as from the file.
TEST(Stdin, TrackFromAPipeGivesTheFilesBytes) {
  for (const char* f : {"ecd/slider_depth.txt", "davis346_apriltag.txt", "gen4_street_evt3.raw", "vga_evt2.raw",
                        "davis346_road.aedat4"}) {
    PLTRACK_REQUIRE_DATA(f);
  }
  TempDir d;
  // A bag of a real recording (see test_rosbag.cpp), and the pltrack binary format.
  io::ReaderOptions davis;
  davis.sensor = SensorSize{240, 180};
  const ReadResult text = read_all(data_file("ecd/slider_depth.txt"), davis);
  BagWriter w("lz4", 64 * 1024);
  w.connection(0, "/dvs/events", "dvs_msgs/EventArray");
  for (std::size_t i = 0; i < text.events.size(); i += 500) {
    const std::vector<Event> part(text.events.begin() + static_cast<std::ptrdiff_t>(i),
                                  text.events.begin() + static_cast<std::ptrdiff_t>(std::min(text.events.size(), i + 500)));
    w.message(0, 0, event_array_msg(240, 180, part));
  }
  write_bytes(d.file("slider.bag"), w.finish());
  ASSERT_EQ(sh(d, "\"$P\" convert " + q(data_file("ecd/slider_depth.txt")) + " " + q(d.file("slider.bin")) +
                      " --sensor 240x180 --quiet").rc, 0);
  const std::vector<Input> inputs = {
      {data_file("davis346_apriltag.txt"), ""},     {data_file("ecd/slider_depth.txt"), "--sensor 240x180"},
      {data_file("gen4_street_evt3.raw"), ""},      {data_file("vga_evt2.raw"), ""},
      {data_file("davis346_road.aedat4"), ""},      {d.file("slider.bag"), ""},
      {d.file("slider.bin"), ""},
  };
  std::size_t rows = 0;
  for (const Input& in : inputs) {
    SCOPED_TRACE(in.file);
    const std::string outs = " --tracks " + q(d.file("t1.csv")) + " --labels " + q(d.file("l1.csv")) + " --summary " +
                             q(d.file("s1.json")) + " --quiet " + in.options;
    const ShellRun file = sh(d, "\"$P\" track " + q(in.file) + outs);
    ASSERT_EQ(file.rc, 0) << file.err;
    const ShellRun piped = sh(d, "cat " + q(in.file) + " | \"$P\" track - --tracks - --labels " + q(d.file("l2.csv")) +
                               " --summary " + q(d.file("s2.json")) + " --quiet " + in.options);
    ASSERT_EQ(piped.rc, 0) << piped.err;
    const std::string tracks = read_bytes(d.file("t1.csv"));
    rows += static_cast<std::size_t>(std::count(tracks.begin(), tracks.end(), '\n'));
    EXPECT_EQ(piped.out, tracks);
    EXPECT_EQ(read_bytes(d.file("l2.csv")), read_bytes(d.file("l1.csv")));
    const std::string s1 = read_bytes(d.file("s1.json")), s2 = read_bytes(d.file("s2.json"));
    EXPECT_EQ(comparable(s2), comparable(s1));
    EXPECT_NE(s2.find("\"delay_median_ms\": "), std::string::npos) << s2;
    EXPECT_NE(s2.find("\"delay_p99_ms\": "), std::string::npos) << s2;
    EXPECT_EQ(s1.find("delay_"), std::string::npos) << "file summaries keep their bytes";
  }
  EXPECT_GT(rows, 100u) << "the recordings gave tracks to compare";
}

TEST(Stdin, InfoReadsAPipe) {
  PLTRACK_REQUIRE_DATA("gen4_street_evt3.raw");
  TempDir d;
  const ShellRun r = sh(d, "cat " + q(data_file("gen4_street_evt3.raw")) + " | \"$P\" info -");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("\"events\": 219596, \"on\": 115532, \"sum_x\": 159113225, \"sum_y\": 85638051"), std::string::npos)
      << r.out;
}

// A bag through the CLI, from the file and from a pipe: info lists the
// topics, --topic picks one, a bad --topic fails naming the bag's topics.
TEST(Stdin, BagTopicsThroughTheCli) {
  TempDir d;
  BagWriter w("bz2");
  w.connection(0, "/imu", "sensor_msgs/Imu");
  w.connection(1, "/left/events", "dvs_msgs/EventArray");
  w.connection(2, "/right/events", "prophesee_event_msgs/EventArray");
  w.message(0, 0, "imu");
  w.message(1, 0, event_array_msg(20, 10, {{1, 1, 1, 1}, {2, 2, 2, 0}}));
  w.message(2, 0, event_array_msg(30, 20, {{3, 25, 15, 1}}));
  w.message(1, 0, event_array_msg(20, 10, {{4, 3, 3, 1}}));
  write_bytes(d.file("a.bag"), w.finish());
  for (const std::string& in : {q(d.file("a.bag")), std::string("- < ") + q(d.file("a.bag"))}) {
    SCOPED_TRACE(in);
    ShellRun r = sh(d, "\"$P\" info " + in);
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_NE(r.out.find("\"format\": \"rosbag\", \"width\": 20, \"height\": 10, \"events\": 3, \"on\": 2"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("\"topic\": \"/left/events\", \"topics\": [{\"topic\": \"/imu\", \"type\": \"sensor_msgs/Imu\", "
                         "\"messages\": 1, \"events\": false},{\"topic\": \"/left/events\", \"type\": \"dvs_msgs/EventArray\", "
                         "\"messages\": 2, \"events\": true},{\"topic\": \"/right/events\""),
              std::string::npos)
        << r.out;
    r = sh(d, "\"$P\" info --topic /right/events " + in);
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_NE(r.out.find("\"width\": 30, \"height\": 20, \"events\": 1, \"on\": 1, \"sum_x\": 25"), std::string::npos) << r.out;
    r = sh(d, "\"$P\" track --topic /nope --tracks " + q(d.file("t.csv")) + " " + in);
    EXPECT_EQ(r.rc, 1);
    EXPECT_NE(r.err.find("no topic /nope in the bag; topics: /imu (sensor_msgs/Imu), /left/events"), std::string::npos)
        << r.err;
    EXPECT_FALSE(std::filesystem::exists(d.file("t.csv")));
  }
}

// Bad input on a pipe: an error naming stdin and the byte, non-zero exit.
// An output path that is a FIFO (or a device such as /dev/null) is written
// in place: a temporary file renamed onto it would replace it (as root,
// `--summary /dev/null` once replaced /dev/null by a regular file).
TEST(SpecialOutputs, FifoIsWrittenInPlaceNotReplaced) {
  TempDir d;
  const std::string fifo = d.file("summary.fifo"), got = d.file("got.json");
  const ShellRun r = sh(d, "set -e; \"$P\" simulate powerline-flight --duration 0.3 --out " + q(d.file("in.bin")) +
                               " --quiet; mkfifo " + q(fifo) + "; timeout 20 cat " + q(fifo) + " > " + q(got) +
                               " & \"$P\" track " + q(d.file("in.bin")) + " --quiet --summary " + q(fifo) +
                               "; wait; test -p " + q(fifo));
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(read_bytes(got).find("\"events\":"), std::string::npos) << "the summary did not come through the FIFO";
  EXPECT_TRUE(std::filesystem::is_fifo(fifo)) << "the FIFO was replaced";
}

TEST(Stdin, BadInputNamesStdinAndTheByte) {
  TempDir d;
  write_bytes(d.file("bad.raw"), std::string("% evt 3.0\n% geometry 10x10\n") + std::string("\x01\x90", 2));
  write_bytes(d.file("garbage"), std::string("\x00\x01\x02\x03", 4));
  ShellRun r = sh(d, "cat " + q(d.file("bad.raw")) + " | \"$P\" track - --tracks -");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("stdin: byte 27: reserved EVT 3.0 word type 0x9"), std::string::npos) << r.err;
  r = sh(d, "cat " + q(d.file("garbage")) + " | \"$P\" info -");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("stdin: byte 0: unknown event file format"), std::string::npos) << r.err;
  r = sh(d, "\"$P\" info - < /dev/null");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("stdin: empty file"), std::string::npos) << r.err;
}

// Writes `bytes` into the standard input of `command` (its output goes
// where the command says) in pieces of random size (1 byte to 64 KiB, a
// record or word cut anywhere), with random pauses (up to 3 ms) between
// some of them; returns the command's exit code.
int pipe_in_pieces(const std::string& command, const std::string& bytes, std::uint32_t seed) {
  std::signal(SIGPIPE, SIG_IGN);  // a command that fails early: a failed write here, not the end of the test
  FILE* p = popen(command.c_str(), "w");
  if (!p) return -1;
  std::mt19937 rng(seed);
  std::size_t at = 0;
  while (at < bytes.size()) {
    const int kind = static_cast<int>(rng() % 4);
    const std::size_t n = kind == 0 ? 1 + rng() % 7 : kind == 1 ? 1 + rng() % 512 : 1 + rng() % 65536;
    const std::size_t k = std::min(n, bytes.size() - at);
    if (std::fwrite(bytes.data() + at, 1, k, p) != k) break;
    std::fflush(p);
    at += k;
    if (rng() % 8 == 0) std::this_thread::sleep_for(std::chrono::microseconds(rng() % 3000));
  }
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Live input as it comes from a camera driver: whatever the arrival
// pattern, every reader and backend gives the file run's tracks and labels.
TEST(Stdin, AnyArrivalPatternGivesTheFilesBytes) {
  for (const char* f : {"ecd/slider_depth.txt", "gen4_street_evt3.raw", "vga_evt2.raw", "davis346_road.aedat4"}) {
    PLTRACK_REQUIRE_DATA(f);
  }
  TempDir d;
  io::ReaderOptions davis;
  davis.sensor = SensorSize{240, 180};
  const ReadResult text = read_all(data_file("ecd/slider_depth.txt"), davis);
  BagWriter w("none");
  w.connection(0, "/dvs/events", "dvs_msgs/EventArray");
  for (std::size_t i = 0; i < text.events.size(); i += 300) {
    const std::vector<Event> part(text.events.begin() + static_cast<std::ptrdiff_t>(i),
                                  text.events.begin() + static_cast<std::ptrdiff_t>(std::min(text.events.size(), i + 300)));
    w.message(0, 0, event_array_msg(240, 180, part));
  }
  write_bytes(d.file("slider.bag"), w.finish());
  ASSERT_EQ(sh(d, "\"$P\" convert " + q(data_file("ecd/slider_depth.txt")) + " " + q(d.file("slider.bin")) +
                      " --sensor 240x180 --quiet").rc, 0);
  ASSERT_EQ(sh(d, "\"$P\" simulate powerline-flight --duration 1.5 --out " + q(d.file("flight.bin")) + " --quiet && \"$P\" convert " +
                      q(d.file("flight.bin")) + " " + q(d.file("flight.txt")) + " --quiet").rc, 0);
  struct Case {
    std::string file, options, backend;
  };
  const std::vector<Case> cases = {
      {data_file("ecd/slider_depth.txt"), "--sensor 240x180", "reference"},
      {d.file("slider.bin"), "", "tbb"},
      {d.file("slider.bag"), "", "reference"},
      {data_file("vga_evt2.raw"), "", "tbb"},
      {data_file("gen4_street_evt3.raw"), "", "opencl"},
      {data_file("davis346_road.aedat4"), "", "reference"},
      {d.file("slider.bin"), "", "opencl"},
      {d.file("flight.bin"), "", "tbb"},
      {d.file("flight.txt"), "", "opencl"},
  };
  std::uint32_t seed = 1;
  std::size_t rows = 0;
  const std::vector<std::string> built = BackendFactory::available();
  for (const Case& c : cases) {
    // A backend this build lacks (the aarch64 build has no opencl): the reference instead.
    const std::string backend = std::find(built.begin(), built.end(), c.backend) != built.end() ? c.backend : "reference";
    SCOPED_TRACE(c.file + " " + backend);
    const std::string opts = " --quiet --backend " + backend + " " + c.options;
    const ShellRun file = sh(d, "\"$P\" track " + q(c.file) + " --tracks " + q(d.file("t1.csv")) + " --labels " +
                                    q(d.file("l1.csv")) + opts);
    ASSERT_EQ(file.rc, 0) << file.err;
    for (int round = 0; round < 2; ++round, ++seed) {
      const int rc = pipe_in_pieces(std::string(PLTRACK_BINARY) + " track - --tracks - --labels " + q(d.file("l2.csv")) +
                                        opts + " > " + q(d.file("t2.csv")) + " 2> " + q(d.file("err")),
                                    read_bytes(c.file), seed);
      ASSERT_EQ(rc, 0) << read_bytes(d.file("err"));
      EXPECT_EQ(read_bytes(d.file("t2.csv")), read_bytes(d.file("t1.csv")));
      EXPECT_EQ(read_bytes(d.file("l2.csv")), read_bytes(d.file("l1.csv")));
    }
    const std::string tracks = read_bytes(d.file("t1.csv"));
    rows += static_cast<std::size_t>(std::count(tracks.begin(), tracks.end(), '\n'));
  }
  EXPECT_GT(rows, 100u) << "the recordings gave tracks to compare";
}

// Overload mode: chunks that come too far behind the stream are shed whole,
// every event still has its label (shed ones "dropped"), and the summary
// counts them. A stream clock running 1000x faster than the pipe delivers
// makes every chunk after the first ones late. Without the flag nothing is
// shed (the file's bytes, AnyArrivalPatternGivesTheFilesBytes); with a file
// the flag is refused.
TEST(Stdin, OverloadShedsWholeChunksAndLabelsThemDropped) {
  TempDir d;
  ASSERT_EQ(sh(d, "\"$P\" simulate powerline-flight --duration 2 --out " + q(d.file("f.bin")) + " --quiet").rc, 0);
  const ShellRun file = sh(d, "\"$P\" track " + q(d.file("f.bin")) + " --quiet --summary " + q(d.file("s1.json")));
  ASSERT_EQ(file.rc, 0) << file.err;
  const ShellRun r = sh(d, "cat " + q(d.file("f.bin")) + " | \"$P\" track - --max-lag-ms 5 --stream-speed 1000 --quiet --labels " +
                               q(d.file("l.csv")) + " --summary " + q(d.file("s2.json")));
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string s1 = read_bytes(d.file("s1.json")), s2 = read_bytes(d.file("s2.json"));
  const auto number = [](const std::string& json, const std::string& key) {
    const auto at = json.find("\"" + key + "\": ");
    return at == std::string::npos ? -1LL : std::stoll(json.substr(at + key.size() + 4));
  };
  const long long events = number(s1, "events"), shed = number(s2, "shed_events");
  EXPECT_EQ(number(s2, "events"), events) << "every event is accounted for";
  EXPECT_GT(shed, 0);
  EXPECT_LT(shed, events) << "the first chunks are on time";
  EXPECT_GT(number(s2, "shed_batches"), 0);
  EXPECT_GE(number(s2, "dropped"), shed) << "shed events are labelled dropped";
  EXPECT_EQ(number(s1, "shed_events"), -1) << "no shedding members without the flag";
  const std::string labels = read_bytes(d.file("l.csv"));
  EXPECT_EQ(static_cast<long long>(std::count(labels.begin(), labels.end(), '\n')), events + 1) << "one label per event";
  const ShellRun refused = sh(d, "\"$P\" track " + q(d.file("f.bin")) + " --max-lag-ms 5");
  EXPECT_EQ(refused.rc, 2);
  EXPECT_NE(refused.err.find("live input"), std::string::npos) << refused.err;
}

// pltrack replay: the recording at its own pace (times --speed) on standard
// output; piped into the tracker it gives the file's tracks.
TEST(Replay, AtTheRecordingsPaceIntoTheTrackerGivesTheFilesTracks) {
  TempDir d;
  ASSERT_EQ(sh(d, "\"$P\" simulate powerline-flight --duration 1 --out " + q(d.file("f.bin")) + " --quiet").rc, 0);
  ASSERT_EQ(sh(d, "\"$P\" track " + q(d.file("f.bin")) + " --quiet --tracks " + q(d.file("t1.csv"))).rc, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const ShellRun r = sh(d, "\"$P\" replay " + q(d.file("f.bin")) + " --speed 2 | \"$P\" track - --tracks - --quiet");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out, read_bytes(d.file("t1.csv")));
  EXPECT_GE(wall, 0.45) << "1 s of stream at 2x takes half a second";
  EXPECT_NE(r.err.find("events replayed (1.000 s of stream at 2x)"), std::string::npos) << r.err;
}

TEST(Replay, FromToLoopAndText) {
  TempDir d;
  ASSERT_EQ(sh(d, "\"$P\" simulate powerline-flight --duration 1 --out " + q(d.file("f.bin")) + " --quiet").rc, 0);
  const ShellRun part = sh(d, "\"$P\" replay " + q(d.file("f.bin")) + " --speed 20 --from 0.25 --to 0.5 --format txt --quiet");
  ASSERT_EQ(part.rc, 0) << part.err;
  ASSERT_FALSE(part.out.empty());
  const double first = std::stod(part.out.substr(0, part.out.find(' ')));
  const std::size_t last_line = part.out.rfind('\n', part.out.size() - 2) + 1;
  const double last = std::stod(part.out.substr(last_line, part.out.find(' ', last_line) - last_line));
  EXPECT_GE(first, 0.25);
  EXPECT_LT(first, 0.251);
  EXPECT_LT(last, 0.5);
  EXPECT_GT(last, 0.499);
  // Three passes: three times the events, in time order (the .bin writer refuses anything else).
  ASSERT_EQ(sh(d, "\"$P\" replay " + q(d.file("f.bin")) + " --speed 50 --loop 3 --quiet > " + q(d.file("three.bin"))).rc, 0);
  const ShellRun one = sh(d, "\"$P\" info " + q(d.file("f.bin")));
  const ShellRun three = sh(d, "\"$P\" info " + q(d.file("three.bin")));
  ASSERT_EQ(three.rc, 0) << three.err;
  const auto events = [](const std::string& json) { return std::stoll(json.substr(json.find("\"events\": ") + 10)); };
  EXPECT_EQ(events(three.out), 3 * events(one.out));
  EXPECT_EQ(sh(d, "\"$P\" replay " + q(d.file("f.bin")) + " --speed 0").rc, 2);
  EXPECT_EQ(sh(d, "\"$P\" replay " + q(d.file("f.bin")) + " --from 0.5 --to 0.2").rc, 2);
}

// Rows come out while the pipe is still open: the first row is written
// before the second half of the recording is sent (5 s later).
TEST(Stdin, TracksToStdoutComeWhileInputStillArrives) {
  PLTRACK_REQUIRE_DATA("davis346_apriltag.txt");
  TempDir d;
  const std::string all = read_bytes(data_file("davis346_apriltag.txt"));
  const std::size_t half = all.find('\n', all.size() / 2) + 1;
  write_bytes(d.file("a.txt"), all.substr(0, half));
  write_bytes(d.file("b.txt"), all.substr(half));
  const ShellRun r = sh(d, "{ cat " + q(d.file("a.txt")) + "; sleep 5; date +%s%N > " + q(d.file("sent")) + "; cat " +
                          q(d.file("b.txt")) + "; } | \"$P\" track - --tracks - --quiet | { read -r header; read -r row; date +%s%N > " +
                          q(d.file("first")) + "; cat > /dev/null; }");
  ASSERT_EQ(r.rc, 0) << r.err;
  const long long sent = std::stoll(read_bytes(d.file("sent")));
  const long long first = std::stoll(read_bytes(d.file("first")));
  EXPECT_LT(first, sent) << "the first track row came only after the whole input";
}

// The latest tick time among the rows of a tracks CSV (-1: no rows).
Micros last_row_time(const std::string& csv) {
  Micros last = -1;
  std::size_t at = csv.find('\n');
  while (at != std::string::npos && at + 1 < csv.size()) {
    last = std::max<Micros>(last, std::stoll(csv.substr(at + 1, csv.find(',', at + 1) - at - 1)));
    at = csv.find('\n', at + 1);
  }
  return last;
}

// A still scene on a live camera: EVT 2.0 time words keep coming while no
// events do. With --time-markers the ticks of that stretch are decided by
// the time words, so their rows are out before the next event arrives;
// without, they wait for it (spec: a tick runs before the first event past
// it). With the option too, any arrival pattern gives the file run's bytes.
TEST(Stdin, TimeWordsDecideTicksWhileNoEventsCome) {
  TempDir d;
  ASSERT_EQ(sh(d, "\"$P\" simulate powerline-flight --duration 2 --out " + q(d.file("flight.bin")) + " --quiet").rc, 0);
  const ReadResult flight = read_all(d.file("flight.bin"));
  constexpr Micros kStill = 1000000, kMoves = 1300000;  // no events in [1.0 s, 1.3 s)
  sample::Evt2 a("% evt 2.0\n% geometry 346x260\n"), b("");
  Micros high = -1, last_a = -1;
  // Time-high words up to t's, one per 64 us step, as a camera sends them.
  const auto time_to = [&](sample::Evt2& s, Micros t) {
    const Micros target = t >> 6 << 6;
    for (Micros h = high < 0 ? target : high + 64; h <= target; h += 64) s.time_high(static_cast<std::uint64_t>(h));
    high = std::max(high, target);
  };
  for (const Event& e : flight.events) {
    if (e.t >= kStill) break;
    time_to(a, e.t);
    a.cd(static_cast<std::uint64_t>(e.t), e.x, e.y, e.p);
    last_a = e.t;
  }
  time_to(a, kMoves - 1);
  for (const Event& e : flight.events) {
    if (e.t < kMoves) continue;
    time_to(b, e.t);
    b.cd(static_cast<std::uint64_t>(e.t), e.x, e.y, e.p);
  }
  write_bytes(d.file("a.raw"), a.bytes);
  write_bytes(d.file("b.raw"), b.bytes);
  write_bytes(d.file("all.raw"), a.bytes + b.bytes);
  for (const bool markers : {true, false}) {
    SCOPED_TRACE(markers ? "--time-markers" : "ticks by events");
    const std::string opts = std::string(" --quiet --backend reference") + (markers ? " --time-markers" : "");
    const ShellRun file = sh(d, "\"$P\" track " + q(d.file("all.raw")) + " --tracks " + q(d.file("t1.csv")) + opts);
    ASSERT_EQ(file.rc, 0) << file.err;
    // The second part comes 3 s later; what the tracker wrote by then is kept.
    const ShellRun live = sh(d, "{ cat " + q(d.file("a.raw")) + "; sleep 3; cp " + q(d.file("t2.csv")) + " " +
                                    q(d.file("then.csv")) + "; cat " + q(d.file("b.raw")) + "; } | \"$P\" track - --tracks -" +
                                    opts + " > " + q(d.file("t2.csv")));
    ASSERT_EQ(live.rc, 0) << live.err;
    EXPECT_EQ(read_bytes(d.file("t2.csv")), read_bytes(d.file("t1.csv")));
    const Micros then = last_row_time(read_bytes(d.file("then.csv")));
    ASSERT_GE(then, 0) << "rows came while the first part was tracked";
    if (markers) {
      EXPECT_GT(then, last_a) << "the still stretch's ticks came before its end";
      EXPECT_LT(then, kMoves);
    } else {
      EXPECT_LE(then, last_a) << "a tick ran before an event past it";
    }
  }
  // Any arrival pattern, every backend built in: the file run's bytes.
  const ShellRun file = sh(d, "\"$P\" track " + q(d.file("all.raw")) + " --time-markers --quiet --tracks " +
                                  q(d.file("t1.csv")) + " --labels " + q(d.file("l1.csv")));
  ASSERT_EQ(file.rc, 0) << file.err;
  std::uint32_t seed = 100;
  for (const std::string& backend : BackendFactory::available()) {
    SCOPED_TRACE(backend);
    const int rc = pipe_in_pieces(std::string(PLTRACK_BINARY) + " track - --time-markers --quiet --backend " + backend +
                                      " --tracks - --labels " + q(d.file("l2.csv")) + " > " + q(d.file("t2.csv")) +
                                      " 2> " + q(d.file("err")),
                                  a.bytes + b.bytes, seed++);
    ASSERT_EQ(rc, 0) << read_bytes(d.file("err"));
    EXPECT_EQ(read_bytes(d.file("t2.csv")), read_bytes(d.file("t1.csv")));
    EXPECT_EQ(read_bytes(d.file("l2.csv")), read_bytes(d.file("l1.csv")));
  }
}

}  // namespace
}  // namespace pltrack::test
