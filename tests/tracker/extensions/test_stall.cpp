// Extension stall_* (tracker/extensions/stall.hpp): a line whose edge stops
// (its events stop) stands at its newest events instead of running on at
// the plane's speed; a line whose events keep coming, or that falls behind
// an edge that speeds up, or that is too sparse to tell, is left alone.
#include <gtest/gtest.h>

#include <cmath>

#include "tracker/extensions/stall.hpp"

namespace pltrack {
namespace {

constexpr double kTheta = 0.4;

// A 200 px line at offset off(t) across itself (t in ms), one event per
// `step` px every 1 ms from t0 to t1.
template <class Offset>
EventSet line_at(Offset off, int t0, int t1, int step = 1) {
  EventSet ev(0);
  for (int tm = t0; tm <= t1; ++tm) {
    const double o = off(tm);
    const double cx = 173 - o * std::sin(kTheta), cy = 130 + o * std::cos(kTheta);
    for (int s = -100; s <= 100; s += step) {
      ev.push_back({static_cast<Micros>(tm) * 1000, static_cast<std::int16_t>(std::lround(cx + s * std::cos(kTheta))),
                    static_cast<std::int16_t>(std::lround(cy + s * std::sin(kTheta)))});
    }
  }
  return ev;
}

// Offset of the fit's line at `at` from the line's true position `o`.
double error_at(const PlaneFit& f, Micros at, double o) {
  const double x = 173 - o * std::sin(kTheta), y = 130 + o * std::cos(kTheta);
  const double nxy = std::sqrt(f.nx * f.nx + f.ny * f.ny);
  const double dt = static_cast<double>(at) / 1000.0 - f.gt_ms;
  return std::fabs((f.nx * (x - f.gx - dt * f.vx) + f.ny * (y - f.gy - dt * f.vy)) / nxy);
}

StallRule rule() {
  StallRule r;
  r.share = 0.25;
  return r;
}

TEST(Stall, ALineWhoseEdgeStopsStandsAtItsNewestEvents) {
  // 400 px/s, then standing at offset 14 from 35 ms on: no more events.
  const auto off = [](double t) { return t <= 35 ? 0.4 * t : 14.0; };
  const EventSet ev = line_at(off, 0, 35);
  const PlaneFit plane = fit_plane(ev.moments(), 1e-6);
  EXPECT_GT(error_at(plane, 45000, 14.0), 3.0) << "the plane runs on";
  ASSERT_TRUE(stalled(plane, ev, 45000, rule()));
  const PlaneFit stood = stand_at_newest(plane, ev, 45000, rule());
  EXPECT_LT(error_at(stood, 45000, 14.0), 0.5);
  EXPECT_LT(error_at(stood, 80000, 14.0), 0.5) << "and stays there";
  EXPECT_EQ(stood.dx, plane.dx);
  EXPECT_EQ(stood.length, plane.length);
}

TEST(Stall, ALineWhoseEventsKeepComingMovesOn) {
  const EventSet ev = line_at([](double t) { return 0.4 * t; }, 0, 45);
  const PlaneFit plane = fit_plane(ev.moments(), 1e-6);
  EXPECT_FALSE(stalled(plane, ev, 45000, rule()));
  // Nor at a moment before its next events (their count within the window is the rate's).
  EXPECT_FALSE(stalled(plane, ev, 45900, rule()));
}

TEST(Stall, ALineFallingBehindAnEdgeThatSpeedsUpIsNotStopped) {
  // 100 px/s, then 800 px/s from 30 ms: the band keeps only the events at
  // its leading side, ahead of the plane, and then none.
  const auto off = [](double t) { return t <= 30 ? 0.1 * t : 3.0 + 0.8 * (t - 30); };
  EventSet ev(0);
  {
    const EventSet all = line_at(off, 0, 45);
    const PlaneFit early = fit_plane(line_at(off, 0, 30).moments(), 1e-6);
    for (const PointEvent& e : all) {
      const double nxy = std::sqrt(early.nx * early.nx + early.ny * early.ny);
      const double dt = static_cast<double>(e.t) / 1000.0 - early.gt_ms;
      const double o = (early.nx * (e.x - early.gx - dt * early.vx) + early.ny * (e.y - early.gy - dt * early.vy)) / nxy;
      if (std::fabs(o) <= 1.8) ev.push_back(e);  // what a 1.8 px band around the slow line takes
    }
  }
  const PlaneFit plane = fit_plane(ev.moments(), 1e-6);
  EXPECT_FALSE(stalled(plane, ev, 45000, rule()));
}

TEST(Stall, ASparseLineIsLeftAlone) {
  // One event per 40 px: its rate predicts fewer than 30 events in 3 ms.
  const EventSet ev = line_at([](double t) { return t <= 35 ? 0.4 * t : 14.0; }, 0, 35, 40);
  const PlaneFit plane = fit_plane(ev.moments(), 1e-6);
  EXPECT_FALSE(stalled(plane, ev, 45000, rule()));
}

TEST(Stall, AStandingLineIsNotStalledAgain) {
  const EventSet ev = line_at([](double t) { return t <= 35 ? 0.4 * t : 14.0; }, 0, 35);
  const PlaneFit stood = stand_at_newest(fit_plane(ev.moments(), 1e-6), ev, 45000, rule());
  EXPECT_FALSE(stalled(stood, ev, 46000, rule())) << "speed 0: nothing to stop";
}

}  // namespace
}  // namespace pltrack
