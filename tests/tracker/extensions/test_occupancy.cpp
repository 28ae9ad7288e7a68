// Extension init_min_occupancy (tracker/extensions/occupancy.hpp): texture
// lined up by chance (a chain of blobs) does not become a line; a line with
// a missing pixel does. Off (the spec), the dotted line is activated.
#include <gtest/gtest.h>

#include "../core_fixture.hpp"

namespace pltrack {
namespace {

using test::CoreTest;
using test::still_segment;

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

}  // namespace
}  // namespace pltrack
