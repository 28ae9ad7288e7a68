// The extensions of the robust preset that act in the checks and the
// geometry refresh (docs/algorithm.md, "Presets"): the motion model, clutter
// rejection at initialization and crossings in the trim. Each test shows
// the rule on both sides, and that the spec's behaviour (the paper preset)
// is what the parameters' defaults give.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core_fixture.hpp"
#include "tracker/motion.hpp"

namespace pltrack {
namespace {

using test::CoreTest;
using test::still_segment;

constexpr double kDeg = std::numbers::pi / 180.0;

// Events of a 300 px line through (173, 130) whose angle is theta0 + w t
// (w in rad/ms) and which moves across itself at v px/ms plus a t^2 (t in
// ms), one event per pixel every 2 ms for 50 ms.
EventSet moving_line(double theta0, double w, double v, double a) {
  EventSet ev(0);
  for (int tm = 0; tm <= 50; tm += 2) {
    const double th = theta0 + w * tm;
    const double off = v * tm + a * tm * tm;
    const double cx = 173 - off * std::sin(th), cy = 130 + off * std::cos(th);
    for (int s = -150; s <= 150; ++s) {
      ev.push_back({static_cast<Micros>(tm) * 1000, static_cast<std::int16_t>(std::lround(cx + s * std::cos(th))),
                    static_cast<std::int16_t>(std::lround(cy + s * std::sin(th)))});
    }
  }
  return ev;
}

double angle_of(const PlaneFit& f) { return std::atan2(f.dy, f.dx); }

// Undirected difference of two direction angles, rad.
double angle_between(double a, double b) {
  const double d = std::fmod(std::fabs(a - b), std::numbers::pi);
  return std::min(d, std::numbers::pi - d);
}

// The fit's line, at time `at`, is how far from the point (x, y)?
double offset_to(const PlaneFit& f, Micros at, double x, double y) {
  const double nxy = std::sqrt(f.nx * f.nx + f.ny * f.ny);
  const double ux = f.nx / nxy, uy = f.ny / nxy;
  const double dt = static_cast<double>(at) / 1000.0 - f.gt_ms;
  const double mx = f.gx + dt * f.vx, my = f.gy + dt * f.vy;
  return std::fabs(ux * (x - mx) + uy * (y - my));
}

TEST(MotionModel, FollowsARotatingLineThatThePlaneFitLagsBehind) {
  // 60 deg/s, as the fast-turn scenario's roll.
  const double w = 60.0 * kDeg / 1000.0;
  const EventSet ev = moving_line(0.3, w, 0.0, 0.0);
  const PlaneFit plane = fit_plane(ev.moments(), 1e-6);
  const Micros at = 52500;
  const double truth = 0.3 + w * 52.5;
  MotionModel off;
  EXPECT_EQ(angle_of(predict_motion(plane, ev, at, off)), angle_of(plane)) << "off: the plane fit itself";
  EXPECT_GT(angle_between(angle_of(plane), truth), 1.0 * kDeg) << "the plane's direction is the mean over the window";
  MotionModel rot;
  rot.rotation = true;
  rot.min_t = 5;
  const PlaneFit moved = predict_motion(plane, ev, at, rot);
  EXPECT_LT(angle_between(angle_of(moved), truth), 0.15 * kDeg);
}

TEST(MotionModel, FollowsADeceleratingLineIntoItsReversal) {
  // Offset 0.5 t - 0.005 t^2 (t in ms): 500 px/s, braking to a stop at 50 ms (a reversal).
  const EventSet ev = moving_line(1.2, 0.0, 0.5, -0.005);
  const PlaneFit plane = fit_plane(ev.moments(), 1e-6);
  const Micros at = 52500;
  const double off = 0.5 * 52.5 - 0.005 * 52.5 * 52.5;
  const double tx = 173 - off * std::sin(1.2), ty = 130 + off * std::cos(1.2);
  EXPECT_GT(offset_to(plane, at, tx, ty), 2.5) << "the constant-velocity plane overshoots";
  MotionModel acc;
  acc.acceleration = true;
  acc.min_t = 5;
  EXPECT_LT(offset_to(predict_motion(plane, ev, at, acc), at, tx, ty), 0.3);
}

TEST(MotionModel, InsignificantTermsAreLeftOut) {
  // A line moving at constant speed: neither a turn nor an acceleration is
  // significant, so the prediction is the plane's own.
  const EventSet ev = moving_line(0.7, 0.0, 0.1, 0.0);
  const PlaneFit plane = fit_plane(ev.moments(), 1e-6);
  MotionModel both;
  both.rotation = both.acceleration = true;
  both.min_t = 5;
  const PlaneFit moved = predict_motion(plane, ev, 52500, both);
  EXPECT_NEAR(angle_of(moved), angle_of(plane), 1e-9);
  EXPECT_NEAR(offset_to(moved, 52500, plane.gx + (52.5 - plane.gt_ms) * plane.vx, plane.gy + (52.5 - plane.gt_ms) * plane.vy),
              0.0, 0.05);
}

// A still dotted horizontal line at y = 150: every third pixel, so a third
// of the 2 px bins is empty, never two in a row (connected for the spec).
std::vector<PointEvent> dotted(int x0, int x1, Micros t0) {
  std::vector<PointEvent> out;
  for (const PointEvent& e : still_segment(x0, 150, x1, 150, t0)) {
    if (e.x % 3 == 0) out.push_back(e);
  }
  return out;
}

using ClutterRejection = CoreTest;

TEST_F(ClutterRejection, TheSpecActivatesADottedLine) {
  add_line(dotted(100, 190, 80000), LineState::Initializing, 0);
  core->advance_to(100000);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].state, LineState::Active);
}

TEST_F(ClutterRejection, ADottedLineIsDeletedWithAMinimumOccupancy) {
  params.init_min_occupancy = 0.85;
  reset();
  add_line(dotted(100, 190, 80000), LineState::Initializing, 0);
  core->advance_to(100000);
  EXPECT_TRUE(lines().empty());
  EXPECT_EQ(core->counts().ids_given, 0u);
}

TEST_F(ClutterRejection, ALineWithOneMissingPixelStillBecomesActive) {
  params.init_min_occupancy = 0.85;
  reset();
  std::vector<PointEvent> pts;
  for (const PointEvent& e : still_segment(100, 150, 180, 150, 80000)) {
    if (e.x != 140) pts.push_back(e);
  }
  add_line(pts, LineState::Initializing, 0);
  core->advance_to(100000);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].state, LineState::Active);
}

// An ACTIVE horizontal line with a 13 px hole at x 161..173 (cut by the
// spec's trim), and a vertical line crossing it in the hole.
class Crossings : public CoreTest {
 protected:
  std::size_t horizontal_events_after_trim(bool bridge, std::int64_t crossing_id) {
    params.bridge_crossings = bridge;
    reset();
    std::vector<PointEvent> pts;
    for (const PointEvent& e : still_segment(100, 150, 190, 150, 10000)) {
      if (e.x < 161 || e.x > 173) pts.push_back(e);
    }
    add_line(pts, LineState::Active, 0, 0);
    add_line(still_segment(167, 110, 167, 190, 10000), crossing_id >= 0 ? LineState::Active : LineState::Initializing, 0,
             crossing_id);
    core->advance_to(20000);
    for (const Line& l : lines()) {
      if (l.id == 0) return l.events.size();
    }
    return 0;
  }
};

TEST_F(Crossings, TheSpecCutsALineWhereAnotherCrossesIt) {
  EXPECT_EQ(horizontal_events_after_trim(false, 1), 61u);
}

TEST_F(Crossings, BridgingKeepsBothSidesOfTheCrossing) {
  EXPECT_EQ(horizontal_events_after_trim(true, 1), 91u - 13u);
}

TEST_F(Crossings, OnlyALineWithAnIdBridges) {
  EXPECT_EQ(horizontal_events_after_trim(true, -1), 61u);
}

}  // namespace
}  // namespace pltrack
