// Extension motion_rotation / motion_acceleration (tracker/extensions/
// motion_model.hpp): the model follows a turning or braking line that the
// spec's constant-velocity plane lags behind, and leaves a line that does
// neither as the plane fit has it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tracker/extensions/motion_model.hpp"

namespace pltrack {
namespace {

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

// Events of the same 300 px line, not turning, at offset off(t) (t in ms)
// across itself, every 2 ms from t0 to t1.
template <class Offset>
EventSet line_at(double theta, Offset off, int t0, int t1) {
  EventSet ev(0);
  for (int tm = t0; tm <= t1; tm += 2) {
    const double o = off(tm);
    const double cx = 173 - o * std::sin(theta), cy = 130 + o * std::cos(theta);
    for (int s = -150; s <= 150; ++s) {
      ev.push_back({static_cast<Micros>(tm) * 1000, static_cast<std::int16_t>(std::lround(cx + s * std::cos(theta))),
                    static_cast<std::int16_t>(std::lround(cy + s * std::sin(theta)))});
    }
  }
  return ev;
}

TEST(MotionModel, ReanchorsOnTheNewestEventsAfterASharpReversal) {
  // 500 px/s, then at 40 ms -500 px/s at once (the hover scenario's sharp
  // reversals): the fit over 50 ms, acceleration and all, still points the
  // old way; the newest 10 ms of events say where the line goes.
  const auto off = [](double t) { return t <= 40 ? 0.5 * t : 20.0 - 0.5 * (t - 40); };
  const EventSet ev = line_at(1.2, off, 0, 50);
  const PlaneFit plane = fit_plane(ev.moments(), 1e-6);
  const Micros at = 52500;
  const double o = off(52.5);
  const double tx = 173 - o * std::sin(1.2), ty = 130 + o * std::cos(1.2);
  MotionModel acc;
  acc.acceleration = true;
  acc.min_t = 5;
  EXPECT_GT(offset_to(predict_motion(plane, ev, at, acc), at, tx, ty), 2.0) << "the model follows late";
  MotionModel re = acc;
  re.reanchor_px = 0.6;
  const PlaneFit moved = predict_motion(plane, ev, at, re);
  EXPECT_LT(offset_to(moved, at, tx, ty), 0.5);
  const double nxy = std::sqrt(moved.nx * moved.nx + moved.ny * moved.ny);
  const double speed = (moved.vx * moved.nx + moved.vy * moved.ny) / nxy;
  const double truth = -0.5 * (std::cos(1.2) * plane.ny - std::sin(1.2) * plane.nx) / nxy;  // -0.5 px/ms along the fit's normal
  EXPECT_NEAR(speed, truth, 0.1);
}

TEST(MotionModel, ReanchoringLeavesALineAtConstantSpeedAsItIs) {
  const EventSet ev = moving_line(0.7, 0.0, 0.3, 0.0);
  const PlaneFit plane = fit_plane(ev.moments(), 1e-6);
  MotionModel acc;
  acc.acceleration = true;
  acc.min_t = 5;
  MotionModel re = acc;
  re.reanchor_px = 0.6;
  const PlaneFit a = predict_motion(plane, ev, 52500, acc), b = predict_motion(plane, ev, 52500, re);
  EXPECT_EQ(a.gx, b.gx);
  EXPECT_EQ(a.gy, b.gy);
  EXPECT_EQ(a.vx, b.vx);
}

TEST(MotionModel, AReanchoredBrakingLineIsPredictedAsWell) {
  // Braking into a reversal (the acceleration term's case): the newest
  // events lag the plane, the line is fitted on them, and lands as close.
  const EventSet ev = moving_line(1.2, 0.0, 0.5, -0.005);
  const PlaneFit plane = fit_plane(ev.moments(), 1e-6);
  const Micros at = 52500;
  const double off = 0.5 * 52.5 - 0.005 * 52.5 * 52.5;
  const double tx = 173 - off * std::sin(1.2), ty = 130 + off * std::cos(1.2);
  MotionModel re;
  re.acceleration = true;
  re.min_t = 5;
  re.reanchor_px = 0.6;
  EXPECT_LT(offset_to(predict_motion(plane, ev, at, re), at, tx, ty), 0.3);
}

}  // namespace
}  // namespace pltrack
