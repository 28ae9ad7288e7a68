// Extension id_handover (tracker/extensions/id_handover.hpp): a line that
// becomes ACTIVE where a line with an ID starved (after a reversal the old
// line overshoots the edge while a new one forms on it) continues that ID;
// the spec gives it a new one. Lines too far apart, or at another angle,
// stay apart.
#include <gtest/gtest.h>

#include "../core_fixture.hpp"

namespace pltrack {
namespace {

using test::CoreTest;
using test::still_segment;

class IdHandoverTest : public CoreTest {
 protected:
  // Line 0 starves from 20 ms on (it hibernates); at 150 ms a new line
  // forms `offset` px beside it, tilted by `dy_px` over its 100 px, and is
  // ACTIVE at the check of 200 ms. Returns the IDs then.
  std::vector<std::int64_t> ids_after(bool handover, double offset, double dy_px = 0) {
    params.id_handover = handover;
    reset();
    add_line(still_segment(100, 150, 200, 150, 0), LineState::Active, 0, 0);
    core->advance_to(150000);
    EXPECT_EQ(lines().size(), 1u);
    add_line(still_segment(100, 150 + offset, 200, 150 + offset + dy_px, 150000), LineState::Initializing, 100000);
    core->advance_to(200000);
    std::vector<std::int64_t> ids;
    for (const Line& l : lines()) ids.push_back(l.id);
    return ids;
  }
};

TEST_F(IdHandoverTest, TheSpecGivesTheNewLineANewId) {
  EXPECT_EQ(ids_after(false, 5), (std::vector<std::int64_t>{0, 1}));
}

TEST_F(IdHandoverTest, TheNewLineContinuesTheStarvedLinesId) {
  EXPECT_EQ(ids_after(true, 5), (std::vector<std::int64_t>{0})) << "the donor is deleted, its ID lives on";
  EXPECT_EQ(core->counts().ids_given, 0u) << "no new ID was given (line 0 came with its own)";
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_NEAR(lines()[0].fit.gy, 155, 0.5) << "the ID is on the new line";
}

TEST_F(IdHandoverTest, NotBeyondTheDistanceOrTheAngle) {
  EXPECT_EQ(ids_after(true, 12), (std::vector<std::int64_t>{0, 1})) << "12 px > handover_distance_px";
  EXPECT_EQ(ids_after(true, 5, 20), (std::vector<std::int64_t>{0, 1})) << "11 deg > handover_angle_deg";
}

}  // namespace
}  // namespace pltrack
