// pltrack track --backend tbb [--threads N]: the reference's bytes, the
// backend's figures in the summary, clear usage errors.
#include <gtest/gtest.h>

#include <thread>

#include "pipeline/backends.hpp"

#include "tests/support/cli.hpp"

namespace pltrack {
namespace {

TEST(TbbCli, TrackWithTheTbbBackendGivesTheReferenceBytes) {
  PLTRACK_REQUIRE_DATA("ecd/shapes_rotation.txt");
  test::TempDir tmp;
  const std::string in = test::shell_quote(test::data_file("ecd/shapes_rotation.txt"));
  const auto a = test::run_cli("track " + in + " --batch 777 --tracks " + tmp.file("a.csv") + " --labels " + tmp.file("a.lab"), tmp);
  ASSERT_EQ(a.code, 0) << a.err;
  const auto b = test::run_cli("track " + in + " --backend tbb --threads 2 --batch 777 --tracks " + tmp.file("b.csv") +
                                   " --labels " + tmp.file("b.lab") + " --summary " + tmp.file("b.json"),
                               tmp);
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_NE(b.err.find("tbb_threads"), std::string::npos) << "the backend's figures are printed: " << b.err;
  EXPECT_TRUE(test::read_file(tmp.file("a.csv")) == test::read_file(tmp.file("b.csv")));
  EXPECT_TRUE(test::read_file(tmp.file("a.lab")) == test::read_file(tmp.file("b.lab")));
  const std::string summary = test::read_file(tmp.file("b.json"));
  EXPECT_NE(summary.find("\"backend\": \"tbb\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"tbb_threads\": 2"), std::string::npos) << summary;
}

TEST(TbbCli, ThreadsDefaultsToEveryHardwareThread) {
  PLTRACK_REQUIRE_DATA("ecd/shapes_rotation.txt");
  test::TempDir tmp;
  const std::string in = test::shell_quote(test::data_file("ecd/shapes_rotation.txt"));
  const auto r = test::run_cli("track " + in + " --backend tbb --summary " + tmp.file("s.json"), tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string summary = test::read_file(tmp.file("s.json"));
  EXPECT_EQ(summary.find("\"tbb_threads\": 0"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"tbb_threads\": "), std::string::npos) << summary;
}

TEST(TbbCli, BadThreadsFailClearly) {
  PLTRACK_REQUIRE_DATA("ecd/shapes_rotation.txt");
  test::TempDir tmp;
  const std::string in = test::shell_quote(test::data_file("ecd/shapes_rotation.txt"));
  for (const char* bad : {"--backend tbb --threads 0", "--backend tbb --threads x", "--backend reference --threads 2"}) {
    const auto r = test::run_cli("track " + in + " " + bad, tmp);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--threads"), std::string::npos) << bad << ": " << r.err;
  }
  const auto u = test::run_cli("track " + in + " --backend nope", tmp);
  EXPECT_NE(u.code, 0);
  EXPECT_NE(u.err.find("tbb"), std::string::npos) << "the error lists the tbb backend: " << u.err;
}

// The default backend, auto, is tbb on a machine with 2 or more hardware
// threads and no GPU: the summary and the stderr line say so.
TEST(TbbCli, AutoRunsTbbWithTwoThreadsAndSaysSo) {
  PLTRACK_REQUIRE_DATA("ecd/shapes_rotation.txt");
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one hardware thread: auto is the reference";
  if (BackendFactory::resolve("auto") == "opencl") GTEST_SKIP() << "a GPU is here: auto is opencl";
  test::TempDir tmp;
  const std::string in = test::shell_quote(test::data_file("ecd/shapes_rotation.txt"));
  const auto r = test::run_cli("track " + in + " --summary " + tmp.file("s.json"), tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(test::read_file(tmp.file("s.json")).find("\"backend\": \"tbb\""), std::string::npos);
  EXPECT_NE(r.err.find("(tbb backend)"), std::string::npos) << r.err;
  const auto ref = test::run_cli("track " + in + " --backend reference --tracks " + tmp.file("t1.csv"), tmp);
  const auto aut = test::run_cli("track " + in + " --tracks " + tmp.file("t2.csv"), tmp);
  ASSERT_EQ(ref.code, 0);
  ASSERT_EQ(aut.code, 0);
  EXPECT_EQ(test::read_file(tmp.file("t2.csv")), test::read_file(tmp.file("t1.csv")));
}

// The three designs give the reference's bytes; they differ in how often
// work is handed between threads (tbb_handoffs, independent of the schedule):
// coarse once per read chunk, medium also per large microbatch and tick
// loop, fine many times more.
TEST(TbbCli, DesignsGiveTheReferencesBytesAndCountTheirHandOvers) {
  test::TempDir tmp;
  const std::string in = tmp.file("d.bin");
  ASSERT_EQ(test::run_cli("simulate dense-64 --duration 1 --quiet --out " + in, tmp).code, 0);
  ASSERT_EQ(test::run_cli("track " + in + " --backend reference --quiet --tracks " + tmp.file("t0.csv") + " --labels " +
                              tmp.file("l0.csv"), tmp).code, 0);
  const auto handoffs = [&](const std::string& design) {
    const auto r = test::run_cli("track " + in + " --backend tbb --threads 2 --tbb-design " + design + " --quiet --tracks " +
                                     tmp.file("t.csv") + " --labels " + tmp.file("l.csv") + " --summary " + tmp.file("s.json"),
                                 tmp);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(test::read_file(tmp.file("t.csv")), test::read_file(tmp.file("t0.csv"))) << design;
    EXPECT_EQ(test::read_file(tmp.file("l.csv")), test::read_file(tmp.file("l0.csv"))) << design;
    const std::string s = test::read_file(tmp.file("s.json"));
    const auto at = s.find("\"tbb_handoffs\": ");
    return at == std::string::npos ? -1LL : std::stoll(s.substr(at + 16));
  };
  const long long coarse = handoffs("coarse"), medium = handoffs("medium"), fine = handoffs("fine");
  EXPECT_GT(coarse, 0);
  EXPECT_GT(medium, 10 * coarse) << "microbatches and ticks of a dense scene";
  EXPECT_GT(fine, medium);
  const auto bad = test::run_cli("track " + in + " --backend tbb --tbb-design nope", tmp);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--tbb-design"), std::string::npos) << bad.err;
}

// --tbb-guard off keeps the parallel path whatever the machine's load: the
// same bytes, and no batch tracked solo; bad values and other backends fail.
TEST(TbbCli, GuardOffStaysParallelWithTheSameBytes) {
  test::TempDir tmp;
  const std::string in = tmp.file("d.bin");
  ASSERT_EQ(test::run_cli("simulate dense-64 --duration 0.5 --quiet --out " + in, tmp).code, 0);
  ASSERT_EQ(test::run_cli("track " + in + " --backend reference --quiet --tracks " + tmp.file("t0.csv"), tmp).code, 0);
  const auto r = test::run_cli("track " + in + " --backend tbb --threads 2 --tbb-guard off --quiet --tracks " + tmp.file("t.csv") +
                                   " --summary " + tmp.file("s.json"),
                               tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(test::read_file(tmp.file("t.csv")), test::read_file(tmp.file("t0.csv")));
  EXPECT_NE(test::read_file(tmp.file("s.json")).find("\"tbb_solo_batches\": 0"), std::string::npos);
  for (const std::string bad : {"--backend tbb --tbb-guard maybe", "--backend reference --tbb-guard off"}) {
    const auto b = test::run_cli("track " + in + " " + bad, tmp);
    EXPECT_EQ(b.code, 2) << bad;
    EXPECT_NE(b.err.find("--tbb-guard"), std::string::npos) << b.err;
  }
}

TEST(TbbCli, HelpNamesTheOptions) {
  test::TempDir tmp;
  const auto r = test::run_cli("track --help", tmp);
  const std::string text = r.out + r.err;
  EXPECT_NE(text.find("--threads N"), std::string::npos) << text;
  EXPECT_NE(text.find("tbb"), std::string::npos) << text;
  EXPECT_NE(text.find("--tbb-guard on|off"), std::string::npos) << text;
}

}  // namespace
}  // namespace pltrack
