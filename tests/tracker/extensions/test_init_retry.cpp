// Extension init_retry_us (tracker/extensions/init_retry.hpp): a line too
// short at the end of its initialization, with nothing beside it, is tested
// again at the next checks instead of being deleted; with texture beside
// it, or once the retries are over, it is deleted as the spec says.
#include <gtest/gtest.h>

#include "../core_fixture.hpp"

namespace pltrack {
namespace {

using test::CoreTest;
using test::still_segment;

class InitRetry : public CoreTest {
 protected:
  // A 60 px INITIALIZING line (short of the 70 px the spec asks), promoted at 0.
  void start(Micros retry_us) {
    params.init_retry_us = retry_us;
    reset();
    add_line(still_segment(100, 150, 160, 150, 60000), LineState::Initializing, 0);
  }
};

TEST_F(InitRetry, TheSpecDeletesAShortLineAtTheEndOfItsPeriod) {
  start(0);
  core->advance_to(100000);
  EXPECT_TRUE(lines().empty());
}

TEST_F(InitRetry, AShortLineWithNothingBesideItIsTestedAgain) {
  start(100000);
  core->advance_to(100000);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].state, LineState::Initializing);
  // It grows to 85 px before the retries are over (its reach grows at each
  // refit): ACTIVE, with an ID.
  for (int k = 0; k < 4; ++k) {
    for (const PointEvent& e : test::segment(100, 150, 185, 150, 100001 + k * 5000, 10)) probe(e.x, e.y, e.t);
  }
  core->advance_to(120000);
  ASSERT_EQ(lines().size(), 1u);
  EXPECT_EQ(lines()[0].state, LineState::Active);
  EXPECT_EQ(lines()[0].id, 0);
}

TEST_F(InitRetry, TheRetriesEnd) {
  start(40000);
  core->advance_to(120000);
  EXPECT_EQ(lines().size(), 1u) << "90 + 40 ms not yet over at 120 ms";
  core->advance_to(140000);
  EXPECT_TRUE(lines().empty());
}

TEST_F(InitRetry, NotWithTextureBesideIt) {
  start(100000);
  for (int i = 0; i < 20; ++i) {
    probe(102 + 3 * i, 146, 60000 + 100 * i);
    probe(102 + 3 * i, 154, 60050 + 100 * i);
  }
  core->advance_to(100000);
  EXPECT_TRUE(lines().empty());
}

}  // namespace
}  // namespace pltrack
