// Extension birth_join_distance_px (tracker/extensions/birth_join.hpp): a
// promotion beside a line that moves differently across itself (a reversal:
// the old line overshoots the edge the new one forms on) joins that line;
// a neighbour moving alike stays a line of its own.
#include <gtest/gtest.h>

#include "made_lines.hpp"
#include "tracker/extensions/birth_join.hpp"

namespace pltrack {
namespace {

using test::made_line;

const MergeRule kMerge{0.99, 3.5, 10.0};

Params rule_on() {
  Params p;
  p.birth_join_distance_px = 10;
  p.birth_join_min_dv_px_s = 30;
  return p;
}

// The existing line at y = 130 moving across itself at v_old; the promoted
// one `offset` px beside it moving at v_new (px/ms).
Line* target(const Params& p, double offset, double v_old, double v_new, std::vector<Line>& lines,
             LineState old_state = LineState::Active) {
  lines = {made_line(173, 130, 0.0, 100, v_old, old_state, 0, p)};
  const Line fresh = made_line(173, 130 + offset, 0.0, 80, v_new, LineState::Initializing, -1, p);
  return birth_join_target(fresh, line_shape(fresh, 0), lines, 0, kMerge, p);
}

TEST(BirthJoin, APromotionBesideALineThatReversedJoinsIt) {
  std::vector<Line> lines;
  const Line* joined = target(rule_on(), 6, 0.2, -0.1, lines);  // 300 px/s apart
  EXPECT_EQ(joined, &lines[0]);
}

TEST(BirthJoin, ANeighbourMovingAlikeStaysApart) {
  std::vector<Line> lines;
  EXPECT_EQ(target(rule_on(), 6, 0.2, 0.19, lines), nullptr);  // 10 px/s apart
}

TEST(BirthJoin, NotBeyondTheBandNorBesideAnInitializingLineNorOff) {
  std::vector<Line> lines;
  EXPECT_EQ(target(rule_on(), 12, 0.2, -0.1, lines), nullptr);
  EXPECT_EQ(target(rule_on(), 6, 0.2, -0.1, lines, LineState::Initializing), nullptr);
  EXPECT_EQ(target(Params{}, 6, 0.2, -0.1, lines), nullptr);
}

}  // namespace
}  // namespace pltrack
