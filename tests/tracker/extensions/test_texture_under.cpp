// Extension hibernated_max_flank (tracker/extensions/texture_under.hpp): a
// hibernated line with texture moving under it (flank events on both
// sides) ends; one that a wire left behind (events on one side) does not,
// nor one whose scene has nearly stopped.
#include <gtest/gtest.h>

#include "made_lines.hpp"
#include "tracker/extensions/scene_motion.hpp"
#include "tracker/extensions/texture_under.hpp"

namespace pltrack {
namespace {

using test::made_line;

constexpr SensorSize kSensor{346, 260};
constexpr Micros kNow = 100000;

Params rule_on() {
  Params p = preset_params("robust");
  EXPECT_GT(p.hibernated_max_flank, 0);
  return p;
}

Line hibernated_with_flanks(double lo, double hi, double own) {
  Line l = made_line(173, 130, 0.3, 80, 0.0, LineState::Hibernated);
  l.ext.flanks.n[0] = lo;
  l.ext.flanks.n[1] = hi;
  l.ext.flanks.own = own;
  return l;
}

TEST(TextureUnder, FlankEventsOnBothSidesEndAHibernatedLine) {
  const Params p = rule_on();
  const SceneMotion unknown(kSensor, p);
  EXPECT_TRUE(texture_under(hibernated_with_flanks(8, 9, 10), kNow, p, unknown));
  EXPECT_FALSE(texture_under(hibernated_with_flanks(0, 30, 10), kNow, p, unknown)) << "one side: the wire moved on";
  EXPECT_FALSE(texture_under(hibernated_with_flanks(4, 4, 0), kNow, p, unknown)) << "fewer than hibernated_min_flank";
  EXPECT_FALSE(texture_under(hibernated_with_flanks(8, 9, 20), kNow, p, unknown)) << "not above 0.5 per event of its own";
  EXPECT_FALSE(texture_under(hibernated_with_flanks(8, 9, 10), kNow, Params{}, unknown)) << "the spec: off";
}

TEST(TextureUnder, NotWhileTheSceneIsSlowAcrossTheLine) {
  const Params p = rule_on();
  SceneMotion still(kSensor, p);
  // Three tracked lines standing still: the scene's motion is known, and zero.
  std::vector<Line> tracked{made_line(100, 100, 0.0, 80, 0.0, LineState::Active, 0),
                            made_line(200, 150, 1.2, 80, 0.0, LineState::Active, 1),
                            made_line(250, 80, 2.2, 80, 0.0, LineState::Active, 2)};
  for (Line& l : tracked) l.last_event_t = kNow;
  still.estimate(kNow, tracked);
  EXPECT_FALSE(texture_under(hibernated_with_flanks(8, 9, 10), kNow, p, still));
}

}  // namespace
}  // namespace pltrack
