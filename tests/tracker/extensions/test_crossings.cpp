// Extension bridge_crossings (tracker/extensions/crossings.hpp): the trim of
// an ACTIVE line bridges the gap a crossing line with an ID leaves in it;
// the spec cuts the line there.
#include <gtest/gtest.h>

#include "../core_fixture.hpp"

namespace pltrack {
namespace {

using test::CoreTest;
using test::still_segment;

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
