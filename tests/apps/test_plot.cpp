// tools/plot.py: the charts are PNGs of the expected size; bad input fails.
#include <gtest/gtest.h>

#include "tests/apps/apps_support.hpp"
#include "tests/render/png_decode.hpp"

namespace pltrack::test {
namespace {

bool have_matplotlib() { return run_shell("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null").code == 0; }

ShellResult plot(const std::string& args) {
  return run_shell("/usr/bin/python3 " + shell_quote(std::string(PLTRACK_SOURCE_DIR) + "/tools/plot.py") + " " + args +
                   " 2>&1");
}

TEST(Plot, TracksEvaluateAndBenchCharts) {
  if (!have_matplotlib()) GTEST_SKIP() << "matplotlib missing for /usr/bin/python3 (scripts/install-deps.sh installs it)";
  TempDir tmp;
  const std::string tracks = tmp.file("t.csv"), truth = tmp.file("g.csv"), q = tmp.file("q.json");
  const std::string rec = tmp.file("f.bin");
  ASSERT_EQ(run_cli("simulate powerline-flight --duration 2 --quiet --out " + shell_quote(rec) + " --truth " + shell_quote(truth), tmp).code, 0);
  ASSERT_EQ(run_cli("track " + shell_quote(rec) + " --quiet --tracks " + shell_quote(tracks), tmp).code, 0);
  ASSERT_EQ(run_cli("evaluate --tracks " + shell_quote(tracks) + " --truth " + shell_quote(truth) + " --summary " + shell_quote(q), tmp).code, 0);
  write_file(tmp.file("b.csv"), "step,ms\nfilter,1.5\nmatch,3.25\ncommit,0.5\n");

  struct Case {
    std::string args;
    int width, height;  // figure inches x 90 dpi
  };
  const Case cases[] = {
      {"tracks " + shell_quote(tracks) + " --out " + shell_quote(tmp.file("a.png")), 1080, 405},
      {"evaluate " + shell_quote(q) + " --out " + shell_quote(tmp.file("b.png")), 990, 360},
      {"bench " + shell_quote(tmp.file("b.csv")) + " --out " + shell_quote(tmp.file("c.png")), 810, 229},
  };
  const char* outs[] = {"a.png", "b.png", "c.png"};
  for (std::size_t i = 0; i < 3; ++i) {
    const ShellResult r = plot(cases[i].args);
    ASSERT_EQ(r.code, 0) << r.out;
    const render::test::Decoded d = render::test::decode_png(read_file(tmp.file(outs[i])));
    ASSERT_TRUE(d.ok) << outs[i] << ": " << d.error;
    EXPECT_EQ(d.width, cases[i].width) << outs[i];
    EXPECT_NEAR(d.height, cases[i].height, 1) << outs[i];
  }
  // pltrack plot picks the chart from the input.
  for (const auto& [input, width] : {std::pair{tracks, 1080}, std::pair{q, 990}}) {
    const CliResult r = run_cli("plot " + shell_quote(input) + " --out " + shell_quote(tmp.file("p.png")), tmp);
    ASSERT_EQ(r.code, 0) << r.err;
    const render::test::Decoded d = render::test::decode_png(read_file(tmp.file("p.png")));
    ASSERT_TRUE(d.ok) << d.error;
    EXPECT_EQ(d.width, width) << input;
  }
  EXPECT_EQ(run_cli("plot " + shell_quote(tracks), tmp).code, 2);  // no --out
  write_file(tmp.file("empty.csv"), "t_us,id,state,x,y,theta_rad,length_px\n");
  const ShellResult empty = plot("tracks " + shell_quote(tmp.file("empty.csv")) + " --out " + shell_quote(tmp.file("e.png")));
  EXPECT_NE(empty.code, 0);
  EXPECT_NE(empty.out.find("no rows"), std::string::npos) << empty.out;
}

}  // namespace
}  // namespace pltrack::test
