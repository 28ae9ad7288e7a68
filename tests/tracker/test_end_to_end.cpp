// End to end on generated events: what a user expects of a tracker.
#include <gtest/gtest.h>

#include <numbers>

#include "support.hpp"

namespace pltrack {
namespace {

using test::Sweep;

constexpr SensorSize kSensor{346, 260};

Sweep vertical_line(double x0, std::vector<std::pair<Micros, double>> knots) {
  Sweep s;
  s.px = x0;
  s.py = 130;
  s.theta = std::numbers::pi / 2;  // direction along y; the normal points along -x
  s.knots = std::move(knots);
  return s;
}

TEST(EndToEnd, OneTranslatingLineGetsExactlyOneIdThatSurvivesFiveSeconds) {
  // Normal (1, 0) offset o: with theta = pi/2, the normal is (-1, 0), so a
  // decreasing offset moves the line to +x.
  const auto ev = test::render({vertical_line(40, {{0, 0.0}, {5'200'000, -260.0}})}, kSensor);
  ASSERT_GT(ev.size(), 10000u);
  const auto out = test::run_reference(ev, kSensor, Params{});
  const auto spans = out.rec.spans();
  ASSERT_EQ(spans.size(), 1u) << "a single line must keep a single ID";
  const auto [first, last] = spans.begin()->second;
  EXPECT_GE(last - first, 4'800'000) << "the ID must survive (almost) the whole 5 s";
  // The track follows the line: x(t) = 40 + 50 px/s * t, within a pixel.
  for (const TrackRow& r : out.rec.rows) {
    const double truth = 40.0 + 260.0 * static_cast<double>(r.t) / 5.2e6;
    EXPECT_NEAR(r.x, truth, 1.5) << "t=" << r.t;
    EXPECT_NEAR(std::abs(r.theta), std::numbers::pi / 2, 0.02);
  }
}

std::vector<Event> stop_and_reverse() {
  // Moves +x at 100 px/s for 1 s, stands still for 300 ms, moves back for 1 s.
  return test::render({vertical_line(100, {{0, 0.0}, {1'000'000, -100.0}, {1'300'000, -100.0}, {2'300'000, 0.0}})},
                      kSensor);
}

TEST(EndToEnd, StopThenReverseKeepsItsIdWithHibernation) {
  const auto out = test::run_reference(stop_and_reverse(), kSensor, Params{});
  const auto spans = out.rec.spans();
  ASSERT_EQ(spans.size(), 1u);
  const auto [first, last] = spans.begin()->second;
  EXPECT_LT(first, 300'000);
  EXPECT_GT(last, 2'000'000) << "the ID survives the pause and the reversal";
  bool hibernated = false;
  for (const TrackRow& r : out.rec.rows) hibernated |= r.state == LineState::Hibernated;
  EXPECT_TRUE(hibernated) << "the pause is bridged by hibernation";
}

TEST(EndToEnd, StopThenReverseGetsANewIdWithoutHibernation) {
  Params p;
  p.hibernation = false;
  const auto out = test::run_reference(stop_and_reverse(), kSensor, p);
  const auto spans = out.rec.spans();
  ASSERT_GE(spans.size(), 2u) << "without hibernation the line dies in the pause";
  // The first ID ends during the pause, a later one covers the way back.
  EXPECT_LT(spans.begin()->second.second, 1'300'000);
  EXPECT_GT(spans.rbegin()->second.second, 2'000'000);
}

TEST(EndToEnd, TwoParallelLinesTwentyPixelsApartKeepTwoIds) {
  const std::vector<std::pair<Micros, double>> motion = {{0, 0.0}, {3'000'000, -150.0}};
  const auto ev = test::render({vertical_line(60, motion), vertical_line(80, motion)}, kSensor);
  const auto out = test::run_reference(ev, kSensor, Params{});
  const auto spans = out.rec.spans();
  ASSERT_EQ(spans.size(), 2u);
  for (const auto& [id, span] : spans) EXPECT_GT(span.second - span.first, 2'500'000) << "id " << id;
  // At every report time, the two tracks are 20 px apart.
  std::map<Micros, std::vector<double>> xs;
  for (const TrackRow& r : out.rec.rows) xs[r.t].push_back(r.x);
  for (const auto& [t, v] : xs) {
    if (v.size() == 2) {
      EXPECT_NEAR(std::abs(v[0] - v[1]), 20.0, 1.5) << "t=" << t;
    }
  }
}

}  // namespace
}  // namespace pltrack
