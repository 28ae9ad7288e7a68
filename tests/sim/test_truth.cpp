// Ground truth: visible segments, the angle convention, the CSV.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/evaluate.hpp"
#include "sim/truth.hpp"
#include "sim_support.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::sim {
namespace {

ImageLine make_line(Vec2 p, double angle, double half = kInfinite) {
  ImageLine l;
  l.p = p;
  l.d = unit(angle);
  l.n = {-l.d.y, l.d.x};
  l.half_length = half;
  return l;
}

TEST(Truth, VisiblePartIsClippedToTheSensorArea) {
  const SensorSize s{346, 260};
  const auto h = visible_part(make_line({172.5, 129.5}, 0.0), s);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->length(), 346.0, 1e-9);  // pixel centres 0..345, area -0.5..345.5
  const auto d = visible_part(make_line({172.5, 129.5}, std::atan2(260.0, 346.0)), s);
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->length(), std::hypot(346.0, 260.0), 1e-6);  // the diagonal
  EXPECT_FALSE(visible_part(make_line({172.5, -10.0}, 0.0), s));
  const auto seg = visible_part(make_line({0.0, 100.0}, 0.0, 30.0), s);  // half of it outside
  ASSERT_TRUE(seg);
  EXPECT_NEAR(seg->length(), 30.5, 1e-9);
}

TEST(Truth, AngleFollowsTheTrackConvention) {
  // Direction angle from the image x axis (y down), folded into (-pi/2, pi/2].
  Scene s = test::moving_line(0, 0.5);
  s.motion = CameraMotion{};
  for (const double a : {0.3, -0.3, M_PI / 2, -M_PI / 2, M_PI - 0.2, 0.0}) {
    s.lines[0].angle = a;
    s.lines[0].point = s.centre();
    const TruthRow r = truth_row(s, 0, 0, 20);
    EXPECT_GT(r.theta, -M_PI / 2);
    EXPECT_LE(r.theta, M_PI / 2);
    EXPECT_NEAR(std::cos(2 * r.theta), std::cos(2 * a), 1e-9);  // same undirected line
    EXPECT_NEAR(std::sin(2 * r.theta), std::sin(2 * a), 1e-9);
    EXPECT_TRUE(r.visible);
  }
  s.lines[0].angle = -M_PI / 2;
  EXPECT_NEAR(truth_row(s, 0, 0, 20).theta, M_PI / 2, 1e-12);
}

TEST(Truth, VisibleNeedsLengthAndContrast) {
  Scene s = test::moving_line(0, 0.5);
  s.motion = CameraMotion{};
  s.lines[0].half_length = 5;  // 10 px segment
  EXPECT_FALSE(truth_row(s, 0, 0, 20).visible);
  EXPECT_TRUE(truth_row(s, 0, 0, 8).visible);
  s.lines[0].half_length = kInfinite;
  s.lines[0].contrast = 0;
  EXPECT_FALSE(truth_row(s, 0, 0, 20).visible);
}

TEST(Truth, CsvHasEveryLineAtEveryIntervalAndReadsBack) {
  pltrack::test::TempDir tmp;
  Scene s = test::moving_line(40, 0.5);
  s.lines.push_back(s.lines[0]);
  s.lines[1].point.x += 20;
  const std::string path = tmp.file("truth.csv");
  EXPECT_EQ(write_truth_csv(s, 100000, 1000, 20, path), 101u * 2u);
  const auto rows = read_truth_csv(path);
  ASSERT_EQ(rows.size(), 202u);
  EXPECT_EQ(rows[0].t, 0);
  EXPECT_EQ(rows[201].t, 100000);
  EXPECT_EQ(rows[201].line, 1);
  EXPECT_NEAR(rows[200].x, 10 + 40 * 0.1, 1e-3);  // the line moved 4 px in 0.1 s
  EXPECT_NEAR(rows[201].x, 30 + 40 * 0.1, 1e-3);
  EXPECT_NEAR(rows[200].length, 48.0, 1e-3);
}

TEST(Truth, AWideLineIsTwoTrueLinesItsEdges) {
  // A cable 8 px wide fires on its two edges, 8 px apart; one 2 px wide is
  // one line to the tracker. With edge truth from 4 px on, the CSV has the
  // wide one's edges (at -+ 4 px along the normal) and the thin one whole.
  pltrack::test::TempDir tmp;
  Scene s = test::moving_line(40, 0.5, 8.0);  // vertical at x = 10 + 40 t: normal (-1, 0)
  s.lines.push_back(s.lines[0]);
  s.lines[1].point.x += 30;
  s.lines[1].width_px = 2.0;
  const auto targets = truth_targets(s, 4.0);
  ASSERT_EQ(targets.size(), 3u);
  EXPECT_EQ(targets[0].line, 0u);
  EXPECT_EQ(targets[0].edge, -1);
  EXPECT_EQ(targets[1].edge, +1);
  EXPECT_EQ(targets[2].line, 1u);
  EXPECT_EQ(targets[2].edge, 0);
  const std::string path = tmp.file("truth.csv");
  EXPECT_EQ(write_truth_csv(s, 100000, 1000, 20, path, 4.0), 101u * 3u);
  const std::string text = pltrack::test::read_file(path);
  EXPECT_EQ(text.rfind(kTruthCsvEdgeHeader, 0), 0u);
  EXPECT_NE(text.find("\n100000,1,"), std::string::npos);
  const auto rows = read_truth_csv(path);  // the cable and edge columns are extra
  ASSERT_EQ(rows.size(), 303u);
  const double centre = 10 + 40 * 0.1;
  EXPECT_EQ(rows[300].line, 0);
  EXPECT_NEAR(std::fabs(rows[300].x - centre), 4.0, 1e-3);
  EXPECT_NEAR(std::fabs(rows[301].x - centre), 4.0, 1e-3);
  EXPECT_NEAR(rows[300].x + rows[301].x, 2 * centre, 1e-3);  // one on each side
  EXPECT_NEAR(rows[302].x, centre + 30, 1e-3);
  // Without edge truth the file is as before: one row per line, no extra columns.
  EXPECT_EQ(write_truth_csv(s, 100000, 1000, 20, path), 101u * 2u);
  EXPECT_EQ(pltrack::test::read_file(path).rfind(kTruthCsvHeader, 0), 0u);
}

}  // namespace
}  // namespace pltrack::sim
