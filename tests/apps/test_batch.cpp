// pltrack batch: every recording's outputs are those of a single
// `pltrack track` run; a bad file gets an error row while the others
// complete; a second run keeps what is done; --force redoes it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "apps_support.hpp"
#include "pipeline/batch.hpp"

namespace pltrack::test {
namespace {

namespace fs = std::filesystem;

// The summary without what differs between two runs of one recording:
// the input's path as given and the timing members.
// Without the timing, the input's name, and the tbb backend's figures that
// follow the machine's load (docs/tbb.md, "A busy core").
std::string deterministic(std::string s) {
  for (const char* key : {"\"input\": ", "\"wall_s\": ", "\"events_per_s\": ", "\"tbb_solo_batches\": ",
                          "\"tbb_grid_builds\": ", "\"tbb_match_chunks\": ", "\"tbb_new_object_tests\": "}) {
    const auto at = s.find(key);
    if (at == std::string::npos) continue;
    auto end = s.find(", \"", at);
    end = end == std::string::npos ? s.rfind('}') : end + 2;
    s.erase(at, end - at);
  }
  return s;
}

class Batch : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(tmp.file("rec/day1"));
    for (int seed : {1, 2, 3}) {
      const std::string f = tmp.file("rec/day1/flight" + std::to_string(seed) + ".bin");
      ASSERT_EQ(run_cli("simulate powerline-flight --seed " + std::to_string(seed) + " --duration 1 --quiet --out " + f, tmp).code, 0);
    }
    ASSERT_EQ(run_cli("simulate rope-yaw --duration 0.5 --quiet --out " + tmp.file("rec/rope.bin"), tmp).code, 0);
    std::ofstream(tmp.file("rec/day1/corrupt.raw")) << "% evt 3.0\n% geometry 10x10\n\x01\x90";
  }
  TempDir tmp;
};

TEST_F(Batch, EveryRecordingAsASingleRunAndAnErrorRowForTheBadOne) {
  const auto r = run_cli("batch " + tmp.file("rec") + " --out " + tmp.file("out") + " --jobs 2 --backend reference --labels --quiet", tmp);
  EXPECT_EQ(r.code, 1) << "a recording failed: the exit code says so";
  for (const std::string name : {"day1/flight1.bin", "day1/flight2.bin", "day1/flight3.bin", "rope.bin"}) {
    SCOPED_TRACE(name);
    const std::string base = tmp.file("out/" + name);
    ASSERT_EQ(run_cli("track " + tmp.file("rec/" + name) + " --backend reference --quiet --tracks " + tmp.file("t.csv") + " --labels " +
                          tmp.file("l.csv") + " --summary " + tmp.file("s.json"), tmp).code, 0);
    EXPECT_EQ(read_file(base + ".tracks.csv"), read_file(tmp.file("t.csv")));
    EXPECT_EQ(read_file(base + ".labels.csv"), read_file(tmp.file("l.csv")));
    EXPECT_EQ(deterministic(read_file(base + ".summary.json")), deterministic(read_file(tmp.file("s.json"))));
  }
  EXPECT_FALSE(fs::exists(tmp.file("out/day1/corrupt.raw.tracks.csv"))) << "nothing of the bad recording";
  const std::vector<BatchRow> rows = parse_batch_csv(read_file(tmp.file("out/summary.csv")));
  ASSERT_EQ(rows.size(), 5u);
  std::size_t errors = 0;
  for (const BatchRow& row : rows) {
    if (row.status == "error") {
      ++errors;
      EXPECT_NE(row.file.find("corrupt.raw"), std::string::npos);
      EXPECT_NE(row.error.find("reserved EVT 3.0 word type"), std::string::npos) << row.error;
    } else {
      EXPECT_EQ(row.status, "ok");
      EXPECT_GT(row.events, 1000u);
      EXPECT_GT(row.duration_s, 0.4);
    }
  }
  EXPECT_EQ(errors, 1u);
}

TEST_F(Batch, ASecondRunKeepsWhatIsDoneAndForceRedoesIt) {
  const std::string cmd = "batch " + tmp.file("rec") + " --out " + tmp.file("out") + " --quiet";
  ASSERT_EQ(run_cli(cmd, tmp).code, 1);
  const std::string tracks = tmp.file("out/rope.bin.tracks.csv");
  const auto before = fs::last_write_time(tracks);
  fs::remove(tmp.file("out/day1/flight2.bin.summary.json"));  // as if killed before it was done
  ASSERT_EQ(run_cli(cmd, tmp).code, 1);
  EXPECT_EQ(fs::last_write_time(tracks), before) << "a complete recording is not tracked again";
  std::size_t kept = 0, ok = 0;
  for (const BatchRow& row : parse_batch_csv(read_file(tmp.file("out/summary.csv")))) {
    kept += row.status == "kept";
    ok += row.status == "ok";
  }
  EXPECT_EQ(kept, 3u);
  EXPECT_EQ(ok, 1u) << "the recording without its summary was tracked again";
  EXPECT_TRUE(fs::exists(tmp.file("out/day1/flight2.bin.summary.json")));
  ASSERT_EQ(run_cli(cmd + " --force", tmp).code, 1);
  EXPECT_NE(fs::last_write_time(tracks), before) << "--force tracks it again";
}

TEST_F(Batch, ListsFilesAndNameClashes) {
  std::ofstream(tmp.file("list.txt")) << "# two of them\n" << tmp.file("rec/rope.bin") << "\n\n" << tmp.file("rec/day1/flight1.bin") << "\n";
  const auto r = run_cli("batch @" + tmp.file("list.txt") + " --out " + tmp.file("out") + " --quiet", tmp);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(parse_batch_csv(read_file(tmp.file("out/summary.csv"))).size(), 2u);
  const auto single = run_cli("batch " + tmp.file("rec/rope.bin") + " --out " + tmp.file("one") + " --quiet", tmp);
  EXPECT_EQ(single.code, 0) << single.err;
  EXPECT_TRUE(fs::exists(tmp.file("one/rope.bin.tracks.csv")));
  fs::create_directories(tmp.file("other"));
  fs::copy_file(tmp.file("rec/rope.bin"), tmp.file("other/rope.bin"));
  const auto clash = run_cli("batch " + tmp.file("rec/rope.bin") + " " + tmp.file("other/rope.bin") + " --out " + tmp.file("x"), tmp);
  EXPECT_EQ(clash.code, 2);
  EXPECT_NE(clash.err.find("the same outputs"), std::string::npos) << clash.err;
  EXPECT_EQ(run_cli("batch " + tmp.file("rec"), tmp).code, 2) << "--out is required";
  EXPECT_EQ(run_cli("batch " + tmp.file("nope") + " --out " + tmp.file("x"), tmp).code, 2);
}

}  // namespace
}  // namespace pltrack::test
