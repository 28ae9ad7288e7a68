// The scene's common motion (tracker/extensions/scene_motion.hpp) and the
// hibernation rule that reads it (scene_hibernation.hpp): estimated from the
// tracked lines' speeds across themselves, it carries a lost line along
// with the scene, and says where the scene has nearly stopped moving a
// line, so that it hibernates early instead of being trimmed apart.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "made_lines.hpp"
#include "tracker/extensions/scene_hibernation.hpp"
#include "tracker/extensions/scene_motion.hpp"

namespace pltrack {
namespace {

using test::made_line;

constexpr SensorSize kSensor{346, 260};

// Eight tracked lines at angles 0, 22.5, ... 157.5 deg, all moved by the
// scene's translation (vx, vy) px/ms: each moves across itself at u . v.
std::vector<Line> translated_scene(double vx, double vy) {
  std::vector<Line> lines;
  for (int k = 0; k < 8; ++k) {
    const double theta = k * std::numbers::pi / 8;
    const double ux = -std::sin(theta), uy = std::cos(theta);
    lines.push_back(made_line(90 + 20 * k, 60 + 15 * k, theta, 80, ux * vx + uy * vy, LineState::Active, k));
  }
  return lines;
}

// Estimates at the checks from..until (every 20 ms), every line tracked at each.
void estimate_until(SceneMotion& scene, std::vector<Line>& lines, Micros until, Micros from = 20000) {
  for (Micros now = from; now <= until; now += 20000) {
    for (Line& l : lines) l.last_event_t = now;
    scene.estimate(now, lines);
  }
}

TEST(SceneMotion, CarriesALostLineWithTheScene) {
  const Params p = preset_params("robust");
  SceneMotion scene(kSensor, p);
  std::vector<Line> lines = translated_scene(0.1, -0.05);  // 100 px/s right, 50 px/s up
  estimate_until(scene, lines, 20000);
  const SceneSnap snap = lines[3].ext.snap_cur;  // where line 3 was at the first check
  ASSERT_TRUE(snap.valid);
  EXPECT_EQ(snap.t, 20000);
  estimate_until(scene, lines, 120000, 40000);
  Point2 at;
  double dx = 0, dy = 0;
  ASSERT_TRUE(scene.carry(snap, 120000, at, dx, dy));
  // 100 ms at (0.1, -0.05) px/ms: 10 px right, 5 px up. The estimate is
  // pulled towards no motion (the ridge of the fit): 75-100 % of it.
  EXPECT_GT(at.x - snap.x, 7.5);
  EXPECT_LT(at.x - snap.x, 10.0);
  EXPECT_LT(at.y - snap.y, -3.75);
  EXPECT_GT(at.y - snap.y, -5.0);
  EXPECT_NEAR(dx * snap.dx + dy * snap.dy, 1.0, 1e-3) << "no roll: the direction stays";
}

TEST(SceneMotion, UnknownWithFewerThanThreeLinesOrBeforeTheHistory) {
  const Params p = preset_params("robust");
  SceneMotion scene(kSensor, p);
  std::vector<Line> two = translated_scene(0.1, 0);
  two.resize(2);
  estimate_until(scene, two, 20000);
  const SceneSnap first = two[0].ext.snap_cur;
  estimate_until(scene, two, 60000, 40000);
  Point2 at;
  double dx = 0, dy = 0;
  EXPECT_FALSE(scene.carry(first, 60000, at, dx, dy));
  EXPECT_FALSE(scene.slow_across(two[0], 60000));
  SceneSnap early = first;
  early.t = -50000;
  SceneMotion known(kSensor, p);
  std::vector<Line> eight = translated_scene(0.1, 0);
  estimate_until(known, eight, 60000);
  EXPECT_FALSE(known.carry(early, 60000, at, dx, dy)) << "before the first estimate";
}

TEST(SceneMotion, SlowAcrossALineThatTheSceneMovesAlong) {
  const Params p = preset_params("robust");
  SceneMotion scene(kSensor, p);
  std::vector<Line> lines = translated_scene(0.1, 0);  // 100 px/s along x
  estimate_until(scene, lines, 40000);
  const Line along = made_line(173, 130, 0.0, 80, 0.0);            // horizontal: the scene moves along it
  const Line across = made_line(173, 130, std::numbers::pi / 2, 80, 0.0);  // vertical: across it
  EXPECT_TRUE(scene.slow_across(along, 40000));
  EXPECT_FALSE(scene.slow_across(across, 40000));
  EXPECT_FALSE(scene.slow_across(along, 80000)) << "the estimate is more than a check old";
}

TEST(SceneHibernation, TheDensityIsTheScenesWhereTheSceneIsSlow) {
  const Params robust = preset_params("robust");
  SceneMotion scene(kSensor, robust);
  std::vector<Line> lines = translated_scene(0.1, 0);
  estimate_until(scene, lines, 40000);
  const Line along = made_line(173, 130, 0.0, 80, 0.0);
  const Line across = made_line(173, 130, std::numbers::pi / 2, 80, 0.0);
  EXPECT_EQ(hibernation_density(along, 40000, robust, scene), robust.hibernation_scene_density);
  EXPECT_EQ(hibernation_density(across, 40000, robust, scene), robust.hibernation_density);
  EXPECT_EQ(hibernation_density(along, 40000, Params{}, scene), Params{}.hibernation_density) << "the spec: off";
}

}  // namespace
}  // namespace pltrack
