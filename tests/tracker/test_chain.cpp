// Spec §6: cluster creation by chain growth over the unassigned surface.
#include <gtest/gtest.h>

#include "core_fixture.hpp"
#include "tracker/chain.hpp"

namespace pltrack {
namespace {

using test::CoreTest;

class ChainTest : public CoreTest {
 protected:
  ChainParams cp = ChainParams::from(Params{});

  // Unassigned events at start + j * (dx, dy), j = from..to, each 1 ms older than the previous.
  void run(int sx, int sy, int dx, int dy, int from, int to, Micros t_first, int p = 1) {
    for (int j = from; j <= to; ++j) unassigned().set(p, sx + j * dx, sy + j * dy, t_first - (j - from) * 1000);
  }
  std::vector<ChainCell> grow(int x, int y, Micros t, int p = 1) {
    std::vector<ChainCell> chain;
    grow_chain(unassigned(), {t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(p)},
               cp, chain);
    return chain;
  }
};

TEST_F(ChainTest, GrowsAStraightChainInEachOfTheEightDirections) {
  for (int k = 0; k < 8; ++k) {
    reset();
    run(100, 100, kDirX[k], kDirY[k], 1, 12, 40000);
    const auto chain = grow(100, 100, 41000);
    ASSERT_EQ(chain.size(), 10u) << "direction " << k;
    for (int j = 0; j < 10; ++j) {
      EXPECT_EQ(chain[j].x, 100 + j * kDirX[k]) << "direction " << k << " step " << j;
      EXPECT_EQ(chain[j].y, 100 + j * kDirY[k]) << "direction " << k << " step " << j;
    }
    EXPECT_TRUE(chain_is_straight(chain, cp));
    // Through the commit: the event founds a cluster of those 10 events.
    EXPECT_EQ(probe(100, 100, 41000), Label::Cluster) << "direction " << k;
    ASSERT_EQ(clusters().size(), 1u);
    EXPECT_EQ(clusters()[0].events.size(), 10u);
    EXPECT_TRUE(clusters()[0].fit.valid);
    // The chain cells and their 3 x 3 neighbourhoods leave the unassigned
    // surface: cells up to j = 10 (next to the last chain cell), not beyond.
    for (int j = 0; j <= 10; ++j) EXPECT_EQ(unassigned().at(1, 100 + j * kDirX[k], 100 + j * kDirY[k]), kNever) << j;
    EXPECT_EQ(unassigned().at(1, 100 + 11 * kDirX[k], 100 + 11 * kDirY[k]), 30000);
  }
}

TEST_F(ChainTest, FirstStepTakesTheNewestFreshNeighbourWithTiesToLowestYThenX) {
  unassigned().set(1, 101, 100, 30000);
  unassigned().set(1, 99, 101, 35000);
  unassigned().set(1, 101, 101, 35000);
  auto chain = grow(100, 100, 40000);
  ASSERT_GE(chain.size(), 2u);
  EXPECT_EQ(chain[1].x, 99);
  EXPECT_EQ(chain[1].y, 101);
  reset();
  unassigned().set(1, 101, 99, 35000);
  unassigned().set(1, 99, 101, 35000);
  chain = grow(100, 100, 40000);
  EXPECT_EQ(chain[1].y, 99) << "lowest y wins a tie";
}

TEST_F(ChainTest, OnlyFreshCellsOfTheSamePolarityCount) {
  run(100, 100, 1, 0, 1, 9, 40000);
  EXPECT_EQ(grow(100, 100, 40000 + 50000).size(), 2u) << "the newest cell is exactly 50 ms old: it counts, the next one not";
  EXPECT_EQ(grow(100, 100, 40000 + 50001).size(), 1u);
  EXPECT_EQ(grow(100, 100, 41000, 0).size(), 1u) << "other polarity";
}

TEST_F(ChainTest, BridgesAOnePixelGapWithADoubledStep) {
  run(100, 100, 1, 0, 1, 3, 40000);
  run(100, 100, 1, 0, 5, 9, 36000);  // x = 104 is missing
  const auto chain = grow(100, 100, 41000);
  ASSERT_EQ(chain.size(), 9u);
  EXPECT_EQ(chain[3].x, 103);
  EXPECT_EQ(chain[4].x, 105) << "the doubled step";
  EXPECT_EQ(chain[8].x, 109) << "and the direction goes on halved";
  EXPECT_EQ(probe(100, 100, 41000), Label::Cluster);
}

TEST_F(ChainTest, DoesNotBridgeATwoPixelGap) {
  run(100, 100, 1, 0, 1, 3, 40000);
  run(100, 100, 1, 0, 6, 12, 36000);
  EXPECT_EQ(grow(100, 100, 41000).size(), 4u);
  EXPECT_EQ(probe(100, 100, 41000), Label::Unassigned) << "4 events are too few for a cluster";
  EXPECT_EQ(unassigned().at(1, 100, 100), 41000) << "and the event is stored as unassigned";
}

TEST_F(ChainTest, StopsAtTenEvents) {
  run(100, 100, 0, 1, 1, 30, 40000);
  EXPECT_EQ(grow(100, 100, 41000).size(), 10u);
}

TEST_F(ChainTest, FollowsTurnsOfFortyFiveDegreesButRejectsABentChain) {
  // Right 4 steps, diagonal 2 steps, down 3 steps.
  const int path[9][2] = {{101, 100}, {102, 100}, {103, 100}, {104, 100}, {105, 101}, {106, 102}, {106, 103}, {106, 104}, {106, 105}};
  for (int j = 0; j < 9; ++j) unassigned().set(1, path[j][0], path[j][1], 40000 - j * 1000);
  const auto chain = grow(100, 100, 41000);
  ASSERT_EQ(chain.size(), 10u);
  EXPECT_EQ(chain[9].x, 106);
  EXPECT_EQ(chain[9].y, 105);
  EXPECT_FALSE(chain_is_straight(chain, cp));
  EXPECT_EQ(probe(100, 100, 41000), Label::Unassigned);
  EXPECT_TRUE(clusters().empty());
}

TEST_F(ChainTest, SevenEventsAreEnoughSixAreNot) {
  run(100, 100, 1, 1, 1, 6, 40000);
  EXPECT_EQ(probe(100, 100, 41000), Label::Cluster);
  reset();
  run(100, 100, 1, 1, 1, 5, 40000);
  EXPECT_EQ(probe(100, 100, 41000), Label::Unassigned);
}

TEST_F(ChainTest, ChainEventsKeepTheTimesOfTheirCells) {
  run(100, 100, 1, 0, 1, 9, 40000);
  probe(100, 100, 41000);
  ASSERT_EQ(clusters().size(), 1u);
  const EventSet& ev = clusters()[0].events;
  EXPECT_EQ(ev.begin()->t, 32000) << "the oldest cell";
  EXPECT_EQ(ev.newest_t(), 41000) << "the new event";
}

}  // namespace
}  // namespace pltrack
