// The CLI as a user runs it: info reproduces the README figures, convert
// works, bad input fails clearly and never damages an existing output.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "tests/io/io_test_util.hpp"
#include "tests/io/sample_files.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::test {
namespace {

struct CliRun {
  int rc = -1;
  std::string out, err;
};

CliRun pltrack(const TempDir& d, const std::string& args) {
  const std::string out = d.file("stdout"), err = d.file("stderr");
  const std::string cmd = std::string("'") + PLTRACK_BINARY + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_bytes(out);
  r.err = read_bytes(err);
  return r;
}

std::string q(const std::string& s) { return "'" + s + "'"; }

// "key": value from info's JSON line.
std::string json_field(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\": ";
  const auto p = json.find(k);
  if (p == std::string::npos) return "<missing " + key + ">";
  const auto e = json.find_first_of(",}", p + k.size());
  return json.substr(p + k.size(), e - p - k.size());
}

struct InfoCase {
  const char* name;
  const char* sensor;  // --sensor, or "" for the header's
  const char* format;
  const char *n, *on, *sum_x, *sum_y;
};

// ../shared/data/README.md
const InfoCase kInfo[] = {
    {"davis346_apriltag.txt", "", "text", "571266", "211043", "118469679", "78763572"},
    {"ecd/shapes_rotation.txt", "davis240", "text", "20000", "8560", "2415079", "2219157"},
    {"ecd/slider_depth.txt", "240x180", "text", "50000", "21147", "5741863", "5095686"},
    {"ecd/dynamic_rotation.txt", "davis240", "text", "30000", "12912", "3979261", "3502454"},
    {"ecd/boxes_rotation.txt", "davis240", "text", "30000", "13540", "3945726", "2879457"},
    {"gen4_street_evt3.raw", "", "evt3", "219596", "115532", "159113225", "85638051"},
    {"vga_evt2.raw", "", "evt2", "521252", "185861", "128979953", "216346680"},
    {"davis346_road.aedat4", "", "aedat4", "6676", "3563", "721626", "1424056"},
};

TEST(Cli, InfoReproducesTheReadme) {
  TempDir d;
  for (const InfoCase& c : kInfo) {
    SCOPED_TRACE(c.name);
    if (!have_data(c.name)) GTEST_SKIP() << c.name << " not found under " << data_dir();
    std::string args = "info " + q(data_file(c.name));
    if (*c.sensor) args += std::string(" --sensor ") + c.sensor;
    const CliRun r = pltrack(d, args);
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_EQ(json_field(r.out, "format"), std::string("\"") + c.format + "\"");
    EXPECT_EQ(json_field(r.out, "events"), c.n);
    EXPECT_EQ(json_field(r.out, "on"), c.on);
    EXPECT_EQ(json_field(r.out, "sum_x"), c.sum_x);
    EXPECT_EQ(json_field(r.out, "sum_y"), c.sum_y);
  }
}

TEST(Cli, ConvertThenInfoKeepsTheFigures) {
  PLTRACK_REQUIRE_DATA("davis346_road.aedat4");
  TempDir d;
  CliRun r = pltrack(d, "convert " + q(data_file("davis346_road.aedat4")) + " " + q(d.file("road.bin")));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("6676 events"), std::string::npos) << r.err;
  r = pltrack(d, "convert " + q(d.file("road.bin")) + " " + q(d.file("road.txt")) + " --quiet");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.err, "");
  r = pltrack(d, "info " + q(d.file("road.txt")));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(json_field(r.out, "events"), "6676");
  EXPECT_EQ(json_field(r.out, "sum_x"), "721626");
  EXPECT_EQ(json_field(r.out, "sum_y"), "1424056");
  r = pltrack(d, "info " + q(d.file("road.bin")));
  EXPECT_EQ(json_field(r.out, "width"), "346");
  EXPECT_EQ(json_field(r.out, "height"), "260");
}

TEST(Cli, ConvertDropInvalid) {
  TempDir d;
  write_bytes(d.file("in.txt"), "1.0 1 1 1\n1.1 500 1 1\n0.9 2 2 0\n1.2 3 3 0\n");
  CliRun r = pltrack(d, "convert " + q(d.file("in.txt")) + " " + q(d.file("out.txt")));
  EXPECT_NE(r.rc, 0);
  EXPECT_FALSE(std::filesystem::exists(d.file("out.txt")));
  r = pltrack(d, "convert " + q(d.file("in.txt")) + " " + q(d.file("out.txt")) + " --drop-invalid");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(read_bytes(d.file("out.txt")), "1.000000 1 1 1\n1.200000 3 3 0\n");
  EXPECT_NE(r.err.find("dropped 1 outside, 1 backwards"), std::string::npos) << r.err;
}

std::string cut_aedat() {
  const std::string whole = sample::aedat_file(1, {{0, "EVTS", 346, 260}},
                                               {{0, sample::aedat_compress(1, sample::aedat_event_packet({{1, 1, 1, true}}))}},
                                               false);
  return whole.substr(0, whole.size() - 10);
}

TEST(Cli, BadInputFailsNamingTheFileAndKeepsTheOutput) {
  TempDir d;
  const std::string out = d.file("out.bin");
  write_bytes(out, "precious earlier output");
  struct Bad {
    std::string name, bytes, what;
  };
  sample::Evt3 vect;
  vect.time(10).addr_y(1).vect8(1);
  const Bad bad[] = {
      {"garbage.raw", std::string("\x00\x01\x02\x03", 4), "unknown event file format"},
      {"empty.txt", "", "empty file"},
      {"line.txt", "1.0 1 1 1\n1.0 1 1\n", "line 2"},
      {"vect.raw", vect.bytes, "without a VECT_BASE_X"},
      {"cut.aedat4", cut_aedat(), "truncated"},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.name);
    write_bytes(d.file(b.name), b.bytes);
    for (const char* cmd : {"info", "convert", "track"}) {
      std::string args = cmd;
      args += ' ';
      args += q(d.file(b.name));
      if (std::string(cmd) == "convert") {
        args += ' ';
        args += q(out);
      }
      const CliRun r = pltrack(d, args);
      EXPECT_EQ(r.rc, 1) << cmd;
      EXPECT_NE(r.err.find(d.file(b.name)), std::string::npos) << cmd << ": " << r.err;
      EXPECT_NE(r.err.find(b.what), std::string::npos) << cmd << ": " << r.err;
    }
    EXPECT_EQ(read_bytes(out), "precious earlier output");
  }
  write_bytes(d.file("events.txt"), "1.0 1 1 1\n");
  const CliRun r = pltrack(d, "convert " + q(d.file("events.txt")) + " " + q(d.file("out.csv")));
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("unknown output extension"), std::string::npos) << r.err;
  EXPECT_EQ(pltrack(d, "convert " + q(d.file("events.txt"))).rc, 2);  // usage
  // Nothing but the inputs, out.bin and the captured streams: no temporary files left.
  for (const auto& e : std::filesystem::directory_iterator(d.path())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

}  // namespace
}  // namespace pltrack::test
