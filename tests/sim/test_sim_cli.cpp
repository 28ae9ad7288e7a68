// pltrack simulate / evaluate from the command line: outputs, determinism,
// errors and exit codes.
#include <gtest/gtest.h>

#include "tests/support/cli.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::test {
namespace {

TEST(SimulateCli, WritesEventsAndTruthDeterministically) {
  TempDir tmp;
  const std::string a = tmp.file("a.bin"), b = tmp.file("b.bin"), ta = tmp.file("a.csv"), tb = tmp.file("b.csv");
  const std::string common = " simulate rope-yaw --seed 4 --duration 0.2 --set noise_rate=0.5 ";
  auto r1 = run_cli(common + "--out " + shell_quote(a) + " --truth " + shell_quote(ta), tmp);
  auto r2 = run_cli(common + "--out " + shell_quote(b) + " --truth " + shell_quote(tb), tmp);
  ASSERT_EQ(r1.code, 0) << r1.err;
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_EQ(read_file(a), read_file(b));
  EXPECT_EQ(read_file(ta), read_file(tb));
  EXPECT_EQ(read_file(ta).substr(0, 42), "t_us,line,x,y,theta_rad,length_px,visible\n");
  // The file is readable by the rest of the project.
  const auto info = run_cli("info " + shell_quote(a), tmp);
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_NE(info.out.find("\"width\": 346"), std::string::npos) << info.out;
}

TEST(SimulateCli, ListsScenariosAndRejectsBadArguments) {
  TempDir tmp;
  const auto list = run_cli("simulate --list", tmp);
  ASSERT_EQ(list.code, 0);
  for (const char* s :
       {"powerline-flight", "rope-yaw", "parallel-pass", "texture-clutter", "dense-64", "reversal", "fast-turn", "hover"}) {
    EXPECT_NE(list.out.find(s), std::string::npos) << s;
  }
  const std::string out = " --out " + shell_quote(tmp.file("x.bin"));
  EXPECT_EQ(run_cli("simulate no-such" + out, tmp).code, 2);
  const auto bad_set = run_cli("simulate rope-yaw --set bogus=1" + out, tmp);
  EXPECT_EQ(bad_set.code, 2);
  EXPECT_NE(bad_set.err.find("frequency_hz"), std::string::npos) << bad_set.err;  // lists the known names
  EXPECT_EQ(run_cli("simulate rope-yaw --seed -3" + out, tmp).code, 2);
  EXPECT_EQ(run_cli("simulate rope-yaw", tmp).code, 2);  // no --out
  EXPECT_EQ(run_cli("simulate rope-yaw --out " + shell_quote(tmp.file("x.dat")), tmp).code, 1);
}

TEST(EvaluateCli, ReportsJsonAndNamesBadInput) {
  TempDir tmp;
  const std::string truth = tmp.file("g.csv"), tracks = tmp.file("t.csv"), summary = tmp.file("q.json");
  write_file(truth, "t_us,line,x,y,theta_rad,length_px,visible\n0,0,100,50,0,300,1\n20000,0,100,50,0,300,1\n");
  write_file(tracks, "t_us,id,state,x,y,theta_rad,length_px,vx_px_s,vy_px_s,events\n"
                     "0,0,ACTIVE,100,50.5,0.01,200,0,0,100\n20000,0,ACTIVE,100,50.5,0.01,200,0,0,100\n");
  const auto r = run_cli("evaluate --tracks " + shell_quote(tracks) + " --truth " + shell_quote(truth) + " --summary " +
                             shell_quote(summary),
                         tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"coverage\": 1.0000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"position_rmse_px\": 0.500"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(summary), r.out);

  write_file(tracks, "t_us,id,state,x,y,theta_rad\n0,0,ACTIVE,1,2,zz\n");
  const auto bad = run_cli("evaluate --tracks " + shell_quote(tracks) + " --truth " + shell_quote(truth), tmp);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find(tracks + ":2"), std::string::npos) << bad.err;
  EXPECT_EQ(run_cli("evaluate --tracks " + shell_quote(tracks), tmp).code, 2);
}

}  // namespace
}  // namespace pltrack::test
