// The event camera model: determinism, sorting, polarity, event counts
// against contrast and threshold, noise rates, refractory period, mismatch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "sim/noise.hpp"
#include "sim/pixel_array.hpp"
#include "sim/random.hpp"
#include "sim/renderer.hpp"
#include "sim/scenarios.hpp"
#include "sim/sim_run.hpp"
#include "sim_support.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/test_data.hpp"

namespace pltrack::sim {
namespace {

using test::ideal_sensor;
using test::moving_line;
using test::run;

std::vector<Event> run_scenario(const std::string& name, double duration_s, std::uint64_t seed,
                                const std::vector<std::pair<std::string, double>>& sets = {}) {
  SimParams p = scenario_params(name);
  p.set("duration_s", duration_s);
  for (const auto& [k, v] : sets) p.set(k, v);
  const Scenario s = build_scenario(name, p, SensorSize{}, seed);
  return run(s.scene, s.sensor, s.duration_us, seed);
}

TEST(Random, CounterHashIsStableAndSpreads) {
  // Fixed expectations would only restate the code; what matters: the same
  // inputs give the same bits, neighbouring inputs give unrelated ones.
  EXPECT_EQ(hash_u64(1, 2, 3), hash_u64(1, 2, 3));
  EXPECT_NE(hash_u64(1, 2, 3), hash_u64(1, 2, 4));
  EXPECT_NE(hash_u64(1, 2, 3), hash_u64(2, 2, 3));
  Rng a(7, Stream::Noise), b(7, Stream::Noise);
  double sum = 0, sq = 0;
  for (int i = 0; i < 20000; ++i) {
    const double u = a.uniform();
    EXPECT_EQ(u, b.uniform());
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sq += u * u;
  }
  EXPECT_NEAR(sum / 20000, 0.5, 0.01);
  EXPECT_NEAR(sq / 20000, 1.0 / 3, 0.01);
}

TEST(Simulator, SameSeedSameEventsDifferentSeedDiffers) {
  const auto a = run_scenario("powerline-flight", 0.5, 11);
  const auto b = run_scenario("powerline-flight", 0.5, 11);
  const auto c = run_scenario("powerline-flight", 0.5, 12);
  ASSERT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
}

TEST(Simulator, FilesAreByteIdenticalForTheSameSeed) {
  pltrack::test::TempDir tmp;
  auto make = [&](std::uint64_t seed, const std::string& tag) {
    SimRunOptions o;
    o.scenario = "texture-clutter";
    o.seed = seed;
    o.duration_s = 0.3;
    o.events_path = tmp.file(tag + ".bin");
    o.truth_path = tmp.file(tag + ".csv");
    simulate_files(o);
    return std::make_pair(pltrack::test::read_file(o.events_path), pltrack::test::read_file(o.truth_path));
  };
  const auto a = make(5, "a"), b = make(5, "b"), c = make(6, "c");
  ASSERT_GT(a.first.size(), 24u + 8u * 1000u);
  EXPECT_TRUE(a.first == b.first);
  EXPECT_TRUE(a.second == b.second);
  EXPECT_FALSE(a.first == c.first);
}

TEST(Simulator, EventsAreSortedAndInsideTheSensorInEveryScenario) {
  for (const ScenarioInfo& info : scenario_list()) {
    SCOPED_TRACE(info.name);
    const auto ev = run_scenario(info.name, 0.25, 3);
    ASSERT_GT(ev.size(), 1000u);
    const SensorSize s;
    for (std::size_t i = 0; i < ev.size(); ++i) {
      ASSERT_TRUE(s.contains(ev[i].x, ev[i].y)) << i;
      ASSERT_LE(ev[i].p, 1);
      ASSERT_GE(ev[i].t, 0);
      ASSERT_LT(ev[i].t, 250000);
      if (i > 0) {
        ASSERT_LE(ev[i - 1].t, ev[i].t) << i;
      }
    }
  }
}

TEST(Simulator, DarkLineMovingRightFiresOffAheadAndOnBehind) {
  const double v = 40, contrast = 0.6;
  const auto ev = run(moving_line(v, contrast), ideal_sensor(), 800000);
  ASSERT_GT(ev.size(), 1000u);
  std::map<std::pair<int, int>, int> first;
  std::size_t off = 0, on = 0, off_swept = 0, on_swept = 0;
  for (const Event& e : ev) {
    const double xc = 10.0 + v * static_cast<double>(e.t) * 1e-6;  // line centre at the event's time
    if (e.p == 0) {
      ++off;
      EXPECT_GT(e.x - xc, 0.0) << "OFF event behind the line at t=" << e.t;
    } else {
      ++on;
      EXPECT_LT(e.x - xc, 0.0) << "ON event ahead of the line at t=" << e.t;
    }
    if (e.x >= 13 && e.x <= 38) {  // columns the line sweeps completely
      first.try_emplace({e.x, e.y}, e.p);
      (e.p ? on_swept : off_swept) += 1;
    }
  }
  for (const auto& [px, p] : first) EXPECT_EQ(p, 0) << "pixel " << px.first << "," << px.second << " started with ON";
  EXPECT_GT(on, 0u);
  EXPECT_GT(off, 0u);
  EXPECT_EQ(first.size(), 26u * 48u);
  // OFF: D/C - 0.5 per pixel from a random start; ON: D/C - 1, because
  // after the OFF events the pixel sits within one threshold below its
  // reference (D = -log(1 - contrast), C = 0.25).
  const double d = -std::log(1 - contrast) / 0.25;
  EXPECT_NEAR(static_cast<double>(on_swept) / static_cast<double>(off_swept), (d - 1) / (d - 0.5), 0.03);
}

// Mean OFF events per pixel that the line swept completely.
double off_per_pixel(double contrast, double threshold) {
  const double v = 30;
  const Scene s = moving_line(v, contrast);
  const auto ev = run(s, ideal_sensor(threshold), 1000000);
  // Columns 13..36 are swept completely (the line goes from x=10 to x=40).
  std::size_t n = 0;
  for (const Event& e : ev) n += (e.p == 0 && e.x >= 13 && e.x <= 36) ? 1 : 0;
  return static_cast<double>(n) / (24.0 * s.sensor.height);
}

TEST(Simulator, EventCountsFollowContrastOverThreshold) {
  // A pixel darkens by D = -log(1 - contrast) when the line covers it. Its
  // reference level starts uniform within +-C, so it fires D/C - 0.5 OFF
  // events on average.
  for (const double c : {0.3, 0.6}) {
    for (const double th : {0.15, 0.3}) {
      const double d = -std::log(1.0 - c);
      if (d / th < 1.0) continue;
      EXPECT_NEAR(off_per_pixel(c, th), d / th - 0.5, 0.12) << "contrast " << c << " threshold " << th;
    }
  }
  EXPECT_GT(off_per_pixel(0.6, 0.15), 2.0 * off_per_pixel(0.6, 0.3));
  EXPECT_GT(off_per_pixel(0.6, 0.2), 2.0 * off_per_pixel(0.3, 0.2));
}

TEST(Simulator, NoMotionGivesOnlyNoiseAtTheConfiguredRate) {
  Scene s = moving_line(0, 0.6);
  s.motion = CameraMotion{};
  SensorSettings st = ideal_sensor();
  EXPECT_TRUE(run(s, st, 2000000).empty());  // a still scene and no noise: silence

  st.noise.rate_hz = 2.0;
  const auto ev = run(s, st, 2000000);
  const double expected = 2.0 * 64 * 48 * 2.0;
  EXPECT_NEAR(static_cast<double>(ev.size()), expected, 5 * std::sqrt(expected));
  std::size_t on = 0;
  std::set<int> pixels;
  for (const Event& e : ev) {
    on += e.p;
    pixels.insert(e.y * 64 + e.x);
  }
  EXPECT_NEAR(static_cast<double>(on) / static_cast<double>(ev.size()), 0.5, 0.03);
  EXPECT_GT(pixels.size(), 64u * 48u * 9 / 10);  // spread over the sensor

  st.noise.rate_hz = 0;
  st.noise.hot_pixels = 3;
  st.noise.hot_rate_hz = 100;
  const auto hot = run(s, st, 2000000);
  std::set<int> hot_px;
  for (const Event& e : hot) hot_px.insert(e.y * 64 + e.x);
  EXPECT_LE(hot_px.size(), 3u);
  EXPECT_NEAR(static_cast<double>(hot.size()), 600.0, 5 * std::sqrt(600.0));
}

TEST(Simulator, RefractoryPeriodSpacesEachPixelsEvents) {
  SensorSettings st = ideal_sensor(0.05);  // many crossings per edge
  st.pixel.refractory_us = 5000;
  CollectSink sink;
  const SimStats stats = simulate(moving_line(50, 0.6), st, 1, 500000, sink);
  ASSERT_GT(sink.events.size(), 500u);
  EXPECT_GT(stats.refractory_drops, 0u);
  std::map<int, Micros> last;
  for (const Event& e : sink.events) {
    const int k = e.y * 64 + e.x;
    if (auto it = last.find(k); it != last.end()) {
      EXPECT_GE(e.t - it->second, 5000);
    }
    last[k] = e.t;
  }
}

TEST(Simulator, ThresholdMismatchHasTheConfiguredSpread) {
  const SensorSize s{200, 100};
  PixelModel m;
  m.threshold_on = m.threshold_off = 0.25;
  m.threshold_sigma = 0.03;
  PixelArray px(s, m, 9, std::vector<double>(20000, 0.0));
  double sum = 0, sq = 0, cross = 0;
  for (std::uint32_t i = 0; i < 20000; ++i) {
    const double on = px.threshold_on(i), off = px.threshold_off(i);
    sum += on;
    sq += on * on;
    cross += (on - 0.25) * (off - 0.25);
  }
  const double mean = sum / 20000, sd = std::sqrt(sq / 20000 - mean * mean);
  EXPECT_NEAR(mean, 0.25, 0.002);
  EXPECT_NEAR(sd, 0.03, 0.003);
  EXPECT_NEAR(cross / 20000, 0.0, 0.0001);  // ON and OFF thresholds are independent
}

TEST(Simulator, StepsKeepMotionBelowTheLimit) {
  // A fast line needs short steps; a slow one may use the longest step.
  const Scene fast = moving_line(2000, 0.6);
  const Renderer r(fast);
  EXPECT_NEAR(r.max_displacement(0, 0.001), 2.0, 1e-9);
  SensorSettings st = ideal_sensor();
  st.step.max_step_px = 0.2;
  CollectSink sink;
  const SimStats s = simulate(fast, st, 1, 10000, sink);
  EXPECT_GE(s.steps, 100u);  // 20 px of motion in 0.2 px steps
  CollectSink sink2;
  EXPECT_EQ(simulate(moving_line(10, 0.6), st, 1, 10000, sink2).steps, 2u);  // 5 ms steps
}

TEST(Simulator, EventsComeFromWhereTheTruthPutsTheLines) {
  SimParams p = scenario_params("powerline-flight");
  p.set("duration_s", 1.0);
  p.set("noise_rate", 0.0);
  p.set("hot_pixels", 0.0);
  const Scenario s = build_scenario("powerline-flight", p, SensorSize{}, 4);
  const auto ev = run(s.scene, s.sensor, s.duration_us, 4);
  ASSERT_GT(ev.size(), 10000u);
  std::size_t near = 0;
  for (const Event& e : ev) {
    double best = 1e9;
    for (std::size_t i = 0; i < s.scene.lines.size(); ++i) {
      const ImageLine l = s.scene.line_at(i, static_cast<double>(e.t) * 1e-6);
      best = std::min(best, std::fabs(l.distance({static_cast<double>(e.x), static_cast<double>(e.y)})));
    }
    // Half the widest line (2 px + 15 %), half the pixel footprint, and the
    // motion within one step (crossing times are interpolated inside it).
    near += best <= 1.15 + 0.5 + 0.2 ? 1 : 0;
  }
  EXPECT_EQ(near, ev.size());
}

TEST(Scenarios, UnknownNamesAndBadValuesAreRejected) {
  EXPECT_THROW(scenario_params("no-such-scenario"), std::invalid_argument);
  SimParams p = scenario_params("rope-yaw");
  EXPECT_THROW(p.set("bogus", "1"), std::invalid_argument);
  EXPECT_THROW(p.set("threshold", "abc"), std::invalid_argument);
  p.set("threshold", "-1");
  EXPECT_THROW(build_scenario("rope-yaw", p, SensorSize{}, 1), std::invalid_argument);
  SimParams q = scenario_params("powerline-flight");
  q.set("lines", "2.5");
  EXPECT_THROW(build_scenario("powerline-flight", q, SensorSize{}, 1), std::invalid_argument);
}

TEST(Scenarios, PowerlineFlightHasPausesAndStaysInFrame) {
  const Scenario s = build_scenario("powerline-flight", scenario_params("powerline-flight"), SensorSize{}, 1);
  ASSERT_EQ(s.scene.lines.size(), 3u);
  EXPECT_EQ(s.duration_us, 60000000);
  int still_ms = 0;
  for (int ms = 0; ms < 60000; ++ms) {
    const double t = ms * 1e-3;
    const Pose a = s.scene.motion.at(t), b = s.scene.motion.at(t + 1e-3);
    if ((b.translation - a.translation).norm() < 1e-9) ++still_ms;
    for (std::size_t i = 0; i < 3; ++i) {
      const ImageLine l = s.scene.line_at(i, a);
      ASSERT_LT(std::fabs(l.distance(s.scene.centre())), 150.0) << "line " << i << " leaves the frame at " << t;
    }
  }
  // Pauses: pause_prob 0.5, 0.3-0.8 s each, moves of about 1-2 s.
  EXPECT_GT(still_ms, 3000);
  EXPECT_LT(still_ms, 30000);
}

TEST(Scenarios, ReversalFlipsTheSpeedWithinTwentyMillisecondsAndStaysInFrame) {
  const Scenario s = build_scenario("reversal", scenario_params("reversal"), SensorSize{}, 2);
  ASSERT_EQ(s.scene.lines.size(), 3u);
  // The middle line (parallax 1) moves at 180 px/s across itself; the
  // outer ones at 0.65 and 1.35 times that.
  auto across = [&](std::size_t i, double t) { return -s.scene.line_at(i, t).distance(s.scene.centre()); };
  int reversals = 0;
  double last_sign = 0;
  for (int ms = 1; ms < 20000; ++ms) {
    const double t = ms * 1e-3;
    const double v = (across(1, t + 1e-4) - across(1, t - 1e-4)) / 2e-4;
    for (std::size_t i = 0; i < 3; ++i) {
      ASSERT_LT(std::fabs(across(i, t)), 125.0) << "line " << i << " leaves the frame at " << t;
    }
    if (std::fabs(v) < 1.0) continue;  // inside a turn
    const double sign = v > 0 ? 1 : -1;
    if (last_sign != 0 && sign != last_sign) ++reversals;
    last_sign = sign;
    // Between turns the speed is the full 180 px/s; a turn lasts 20 ms, so
    // 21 ms after a time inside a turn the speed is full again.
    if (std::fabs(v) < 179.0) {
      const double after = (across(1, t + 0.0211) - across(1, t + 0.0209)) / 2e-4;
      EXPECT_NEAR(std::fabs(after), 180.0, 1.0) << "a turn longer than 20 ms at " << t;
    }
  }
  // 2 x 35 px (+-15 %) at 180 px/s: a reversal every 0.39 s or so.
  EXPECT_GT(reversals, 40);
  EXPECT_LT(reversals, 65);
}

TEST(Scenarios, HoverSwingsAcrossTheCablesWithSharpAndSmoothReversals) {
  const SimParams p = scenario_params("hover");
  const Scenario s = build_scenario("hover", p, SensorSize{}, 4);
  ASSERT_EQ(s.scene.lines.size(), 3u);
  EXPECT_NEAR(s.scene.lines[0].width_px, 1.5, 1e-9);  // the default mix
  EXPECT_NEAR(s.scene.lines[2].width_px, 9.0, 1e-9);
  EXPECT_EQ(s.edge_truth_min_px, 4.0);
  // The middle cable's offset from the image centre, across it.
  auto across = [&](double t) { return -s.scene.line_at(1, t).distance(s.scene.centre()); };
  struct Extreme {
    double t, offset, still_ms;  // still_ms: how long the speed stays under 20 % of the swing's mean around it
  };
  std::vector<Extreme> ext;
  double prev_v = 0;
  for (int us = 100; us < 20'000'000; us += 100) {
    const double t = us * 1e-6;
    const double v = (across(t + 5e-5) - across(t - 5e-5)) / 1e-4;
    ASSERT_LT(std::fabs(across(t)), 61.0) << "beyond the largest amplitude at " << t;
    if (prev_v != 0 && (v > 0) != (prev_v > 0)) ext.push_back({t, across(t), 0});
    prev_v = v;
  }
  ASSERT_GT(ext.size(), 10u);
  int sharp = 0, smooth = 0;
  for (std::size_t i = 1; i + 1 < ext.size(); ++i) {
    const double half = ext[i].t - ext[i - 1].t;
    EXPECT_GT(half, 0.5 / 3.0 * 0.9) << "faster than 3 Hz before " << ext[i].t;
    EXPECT_LT(half, 0.5 / 0.3 * 1.1) << "slower than 0.3 Hz before " << ext[i].t;
    EXPECT_GT(std::fabs(ext[i].offset), 9.0) << ext[i].t;
    const double mean = std::fabs(ext[i].offset - ext[i - 1].offset) / half;
    double slow_ms = 0;
    for (double dt = -0.1; dt <= 0.1; dt += 1e-4) {
      const double t = ext[i].t + dt;
      if (std::fabs((across(t + 5e-5) - across(t - 5e-5)) / 1e-4) < 0.2 * mean) slow_ms += 0.1;
    }
    // Sharp: the speed falls and comes back within the 20 ms turn; smooth:
    // a cubic extreme spends 7 % of a half period (11 ms at 3 Hz) or more below 20 %.
    (slow_ms <= 8.0 ? sharp : smooth) += 1;
  }
  EXPECT_GE(sharp, 3);
  EXPECT_GE(smooth, 3);
}

TEST(Scenarios, HoverCableEdgesFireOppositePolarities) {
  // One 8 px cable: while it moves one way, the edge ahead (dark coming
  // in) fires OFF and the edge behind fires ON; both flip at a reversal.
  SimParams p = scenario_params("hover");
  p.set("cables", 1);
  p.set("cable_width_px", 8);
  p.set("noise_rate", 0);
  p.set("hot_pixels", 0);
  p.set("sharp_fraction", 1);
  const Scenario s = build_scenario("hover", p, SensorSize{}, 3);
  CollectSink sink;
  simulate(s.scene, s.sensor, 3, 2'000'000, sink);
  ASSERT_GT(sink.events.size(), 5000u);
  std::size_t agree = 0, against = 0;
  for (const Event& e : sink.events) {
    const double t = static_cast<double>(e.t) * 1e-6;
    const ImageLine l = s.scene.line_at(0, t);
    const double v = (s.scene.line_at(0, t + 1e-4).distance(l.p) - s.scene.line_at(0, t - 1e-4).distance(l.p)) / 2e-4;
    const double d = l.distance({static_cast<double>(e.x), static_cast<double>(e.y)});
    if (std::fabs(v) < 20 || std::fabs(std::fabs(d) - 4.0) > 2.0) continue;  // near an edge, moving
    // The line moves along +n when it is closer now from the -n side than
    // a moment ago; the edge on the side it moves to is ahead.
    const bool ahead = (d > 0) == (v < 0);
    const bool expected_on = !ahead;
    (e.p == (expected_on ? 1 : 0) ? agree : against) += 1;
  }
  ASSERT_GT(agree + against, 2000u);
  EXPECT_GT(static_cast<double>(agree) / static_cast<double>(agree + against), 0.9);
}

}  // namespace
}  // namespace pltrack::sim
