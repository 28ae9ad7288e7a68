// Streaming the lines of a frame from tracks and truth CSVs.
#include <gtest/gtest.h>

#include "io/input_error.hpp"
#include "render/line_rows.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::render {
namespace {

using pltrack::test::TempDir;
using pltrack::test::write_file;

const char* kTracks =
    "t_us,id,state,x,y,theta_rad,length_px,vx_px_s,vy_px_s,events\n"
    "20000,0,ACTIVE,10,20,0.1,30,100,0,50\n"
    "20000,-1,INITIALIZING,50,60,0.2,40,0,0,50\n"
    "40000,0,HIBERNATED,12,20,0.1,30,0,0,50\n"
    "100000,1,ACTIVE,70,20,0.1,30,0,0,50\n";

TEST(LineRows, LatestGroupAtOrBeforeTheFrameWithinTheHold) {
  TempDir tmp;
  write_file(tmp.file("t.csv"), kTracks);
  LineRowSource src(tmp.file("t.csv"), LineRowSource::Kind::Tracks);
  EXPECT_TRUE(src.at(10000, 20000).empty());  // before the first report
  const auto& g = src.at(25000, 20000);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].kind, LineKind::Active);
  EXPECT_EQ(g[1].kind, LineKind::Initializing);
  EXPECT_DOUBLE_EQ(at_time(g[0], 30000).x, 11.0);  // moved by vx = 100 px/s for 10 ms
  const auto& h = src.at(40000, 20000);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0].kind, LineKind::Hibernated);
  EXPECT_TRUE(src.at(70000, 20000).empty());  // 30 ms after the last report: its lines are gone
  ASSERT_EQ(src.at(100000, 20000).size(), 1u);
  EXPECT_EQ(src.at(100000, 20000)[0].id, 1);
}

TEST(LineRows, TruthSkipsInvisibleLines) {
  TempDir tmp;
  write_file(tmp.file("g.csv"),
             "t_us,line,x,y,theta_rad,length_px,visible\n0,0,1,2,0,10,1\n0,1,5,5,0,10,0\n50000,0,2,2,0,10,1\n");
  LineRowSource src(tmp.file("g.csv"), LineRowSource::Kind::Truth);
  const auto& g = src.at(10000, 1000000);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].kind, LineKind::Truth);
  EXPECT_EQ(g[0].id, 0);
}

TEST(LineRows, BadFilesNameTheLine) {
  TempDir tmp;
  write_file(tmp.file("b.csv"), "t_us,id,state,x,y,theta_rad,length_px\n40000,0,ACTIVE,1,2,0,5\n20000,0,ACTIVE,1,2,0,5\n");
  LineRowSource back(tmp.file("b.csv"), LineRowSource::Kind::Tracks);
  try {
    back.at(50000, 20000);
    FAIL() << "no error for times going backwards";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.csv:3"), std::string::npos) << e.what();
  }
  write_file(tmp.file("s.csv"), "t_us,id,state,x,y,theta_rad,length_px\n0,0,SLEEPING,1,2,0,5\n");
  LineRowSource state(tmp.file("s.csv"), LineRowSource::Kind::Tracks);
  EXPECT_THROW(state.at(0, 20000), io::InputError);
  write_file(tmp.file("c.csv"), "t_us,id,x,y\n");
  EXPECT_THROW(LineRowSource(tmp.file("c.csv"), LineRowSource::Kind::Tracks), io::InputError);
}

}  // namespace
}  // namespace pltrack::render
