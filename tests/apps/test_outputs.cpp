// Outputs from the command line: "-" is standard output, missing folders
// are created, binary labels, the relative-time column (off by default).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <sstream>

#include "pipeline/recorder.hpp"
#include "tests/apps/apps_support.hpp"

namespace pltrack::test {
namespace {

TEST(Outputs, DashIsStandardOutput) {
  TempDir tmp;
  const std::string rec = small_recording(tmp);
  const std::string file = tmp.file("t.csv");
  ASSERT_EQ(run_cli("track " + shell_quote(rec) + " --quiet --tracks " + shell_quote(file), tmp).code, 0);
  const CliResult r = run_cli("track " + shell_quote(rec) + " --quiet --tracks -", tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(r.out.size(), 200u);
  EXPECT_EQ(r.out, read_file(file));
  EXPECT_FALSE(std::filesystem::exists(tmp.file("-")));
  const CliResult s = run_cli("track " + shell_quote(rec) + " --quiet --summary -", tmp);
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(s.out.substr(0, 1), "{");
  EXPECT_NE(s.out.find("\"lines_with_id\""), std::string::npos);
}

TEST(Outputs, MissingFoldersAreCreated) {
  TempDir tmp;
  const std::string rec = tmp.file("a/b/rope.bin"), tracks = tmp.file("c/d/t.csv"), summary = tmp.file("e/s.json");
  const CliResult sim = run_cli("simulate rope-yaw --duration 0.2 --quiet --out " + shell_quote(rec) + " --truth " +
                                    shell_quote(tmp.file("a/g/truth.csv")),
                                tmp);
  ASSERT_EQ(sim.code, 0) << sim.err;
  const CliResult r =
      run_cli("track " + shell_quote(rec) + " --quiet --tracks " + shell_quote(tracks) + " --summary " + shell_quote(summary), tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(tracks));
  EXPECT_TRUE(std::filesystem::exists(summary));
  EXPECT_TRUE(std::filesystem::exists(tmp.file("a/g/truth.csv")));
  // A folder that cannot be made: a clear error naming the output, exit 1.
  write_file(tmp.file("plain"), "x");
  const CliResult bad = run_cli("track " + shell_quote(rec) + " --quiet --tracks " + shell_quote(tmp.file("plain/t.csv")), tmp);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("plain/t.csv"), std::string::npos) << bad.err;
}

TEST(Outputs, BinaryLabelsHoldTheSameLabelsInFiveBytesAnEvent) {
  TempDir tmp;
  const std::string rec = small_recording(tmp);
  const std::string csv = tmp.file("l.csv"), bin = tmp.file("l.bin");
  ASSERT_EQ(run_cli("track " + shell_quote(rec) + " --quiet --labels " + shell_quote(csv), tmp).code, 0);
  ASSERT_EQ(run_cli("track " + shell_quote(rec) + " --quiet --labels " + shell_quote(bin), tmp).code, 0);
  const std::string b = read_file(bin);
  ASSERT_GE(b.size(), 8u);
  EXPECT_EQ(b.compare(0, 8, std::string(kLabelBinaryMagic, 8)), 0);
  // The same rows as the CSV, decoded here independently.
  std::istringstream in(read_file(csv));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line + "\n", kLabelCsvHeader);
  std::size_t i = 0, lines_seen = 0;
  const char* names[] = {"filtered", "dropped", "line", "cluster", "unassigned"};
  while (std::getline(in, line)) {
    ASSERT_LE(8 + 5 * (i + 1), b.size());
    const auto* rec5 = reinterpret_cast<const unsigned char*>(b.data() + 8 + 5 * i);
    ASSERT_LT(rec5[0], 5);
    std::int32_t object = 0;
    std::uint32_t u = rec5[1] | (rec5[2] << 8) | (rec5[3] << 16) | (static_cast<std::uint32_t>(rec5[4]) << 24);
    std::memcpy(&object, &u, 4);
    EXPECT_EQ(line, std::to_string(i) + "," + names[rec5[0]] + "," + std::to_string(object));
    lines_seen += rec5[0] == 2;
    ++i;
  }
  EXPECT_EQ(b.size(), 8 + 5 * i);
  EXPECT_GT(i, 10000u);
  EXPECT_GT(lines_seen, 1000u);
}

TEST(Outputs, RelativeTimeColumnOnlyWhenAsked) {
  TempDir tmp;
  // Absolute Unix times, as a real recording has: shift a simulated one by 1.7e9 s.
  const std::string rec = small_recording(tmp), txt = tmp.file("rope.txt"), unix_txt = tmp.file("unix.txt");
  ASSERT_EQ(run_cli("convert --quiet " + shell_quote(rec) + " " + shell_quote(txt), tmp).code, 0);
  std::istringstream in(read_file(txt));
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      out += line + "\n";
      continue;
    }
    const auto dot = line.find('.');
    out += std::to_string(1700000000 + std::stoll(line.substr(0, dot))) + line.substr(dot) + "\n";
  }
  write_file(unix_txt, out);
  const std::string plain = tmp.file("plain.csv"), rel = tmp.file("rel.csv");
  ASSERT_EQ(run_cli("track " + shell_quote(unix_txt) + " --quiet --tracks " + shell_quote(plain), tmp).code, 0);
  ASSERT_EQ(run_cli("track " + shell_quote(unix_txt) + " --quiet --relative-time --tracks " + shell_quote(rel), tmp).code, 0);
  const std::string p = read_file(plain), r = read_file(rel);
  EXPECT_EQ(p.substr(0, p.find('\n') + 1), kTrackCsvHeader);  // default: the pinned format
  EXPECT_EQ(r.substr(0, r.find('\n') + 1), std::string(kTrackCsvHeader).insert(std::strlen(kTrackCsvHeader) - 1, ",t_rel_s"));
  // Every row: the plain row plus the seconds since the first event.
  std::istringstream ps(p), rs(r);
  std::string pl, rl;
  std::getline(ps, pl);
  std::getline(rs, rl);
  std::size_t rows = 0;
  while (std::getline(ps, pl) && std::getline(rs, rl)) {
    ASSERT_EQ(rl.compare(0, pl.size() + 1, pl + ","), 0) << rl;
    const double t_rel = std::stod(rl.substr(pl.size() + 1));
    EXPECT_GT(t_rel, 0.0);
    EXPECT_LT(t_rel, 0.6);
    EXPECT_GT(std::stoll(pl.substr(0, pl.find(','))), 1700000000000000LL);
    ++rows;
  }
  EXPECT_GT(rows, 5u);
}

}  // namespace
}  // namespace pltrack::test
