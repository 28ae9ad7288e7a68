// Spec §3: refractory and neighbourhood filter.
#include <gtest/gtest.h>

#include <random>

#include "tracker/sae_filter.hpp"

namespace pltrack {
namespace {

constexpr SensorSize kSensor{346, 260};

class FilterTest : public ::testing::Test {
 protected:
  Surface sae{kSensor};
  FilterParams fp = FilterParams::from(Params{});

  // Three fresh same-polarity neighbours of (x, y), so that only the rule under test decides.
  void three_neighbours(int p, int x, int y, Micros t) {
    sae.set(p, x + 1, y, t);
    sae.set(p, x, y + 1, t);
    sae.set(p, x - 1, y - 1, t);
  }
};

TEST_F(FilterTest, RefractorySamePolarityRejectsBelowEightMilliseconds) {
  three_neighbours(1, 50, 50, 5000);
  sae.set(1, 50, 50, 0);
  EXPECT_FALSE(filter_verdict(sae, {7999, 50, 50, 1}, fp));
  EXPECT_TRUE(filter_verdict(sae, {8000, 50, 50, 1}, fp));
}

TEST_F(FilterTest, RefractoryOppositePolarityRejectsBelowOneMillisecond) {
  three_neighbours(1, 50, 50, 9000);
  sae.set(0, 50, 50, 9000);
  EXPECT_FALSE(filter_verdict(sae, {9999, 50, 50, 1}, fp));
  EXPECT_TRUE(filter_verdict(sae, {10000, 50, 50, 1}, fp));
}

TEST_F(FilterTest, NeighbourhoodNeedsThreeSamePolarityCells) {
  sae.set(1, 51, 50, 1000);
  sae.set(1, 48, 52, 1000);  // corner of the 5 x 5 window
  EXPECT_FALSE(filter_verdict(sae, {2000, 50, 50, 1}, fp)) << "two neighbours are not enough";
  sae.set(0, 49, 49, 1000);
  EXPECT_FALSE(filter_verdict(sae, {2000, 50, 50, 1}, fp)) << "opposite polarity does not count";
  sae.set(1, 53, 50, 1000);
  EXPECT_FALSE(filter_verdict(sae, {2000, 50, 50, 1}, fp)) << "outside the 5 x 5 window";
  sae.set(1, 50, 48, 1000);
  EXPECT_TRUE(filter_verdict(sae, {2000, 50, 50, 1}, fp));
}

TEST_F(FilterTest, NeighbourAgeLimitIsInclusive) {
  sae.set(1, 51, 50, 0);
  sae.set(1, 49, 50, 0);
  sae.set(1, 50, 51, 0);
  EXPECT_TRUE(filter_verdict(sae, {70000, 50, 50, 1}, fp)) << "exactly 70 ms old counts";
  EXPECT_FALSE(filter_verdict(sae, {70001, 50, 50, 1}, fp));
}

TEST_F(FilterTest, OwnCellIsNotANeighbour) {
  sae.set(1, 51, 50, 1000);
  sae.set(1, 49, 50, 1000);
  sae.set(1, 50, 50, -10000);  // an old event at the centre: refractory passes, and it must not count
  EXPECT_FALSE(filter_verdict(sae, {2000, 50, 50, 1}, fp));
}

TEST_F(FilterTest, WindowIsClippedAtTheBorderWithoutWrapping) {
  // Cells that a wrapped index would read: the end of the previous row and the last row.
  sae.set(1, kSensor.width - 1, 0, 1000);
  sae.set(1, kSensor.width - 2, 1, 1000);
  sae.set(1, kSensor.width - 1, kSensor.height - 1, 1000);
  sae.set(1, 1, 0, 1000);
  sae.set(1, 0, 2, 1000);
  EXPECT_FALSE(filter_verdict(sae, {2000, 0, 0, 1}, fp));
  sae.set(1, 2, 2, 1000);
  EXPECT_TRUE(filter_verdict(sae, {2000, 0, 0, 1}, fp));
  // And at the opposite corner.
  Surface s2{kSensor};
  s2.set(0, kSensor.width - 2, kSensor.height - 1, 1000);
  s2.set(0, kSensor.width - 1, kSensor.height - 3, 1000);
  s2.set(0, kSensor.width - 3, kSensor.height - 2, 1000);
  EXPECT_TRUE(filter_verdict(s2, {2000, static_cast<std::uint16_t>(kSensor.width - 1),
                                  static_cast<std::uint16_t>(kSensor.height - 1), 0},
                             fp));
}

TEST(SaeFilter, EveryEventWritesItsCellEvenWhenRejected) {
  SaeFilter f(kSensor, Params{});
  // Neighbours so that only refractory decides.
  for (int dx = 1; dx <= 2; ++dx) f.process({0, static_cast<std::uint16_t>(50 + dx), 50, 1});
  f.process({0, 50, 52, 1});
  EXPECT_TRUE(f.process({1000, 50, 50, 1})) << "three fresh neighbours";
  EXPECT_FALSE(f.process({6000, 50, 50, 1})) << "5 ms after the previous one: refractory";
  // 11 ms after the first event, but 6 ms after the rejected one, which wrote its cell.
  EXPECT_FALSE(f.process({12000, 50, 50, 1}));
  EXPECT_TRUE(f.process({20000, 50, 50, 1}));
  EXPECT_EQ(f.surface().at(1, 50, 50), 20000);
}

// SaeFilter (compact 32-bit surface, moving base) against filter_verdict on
// the 64-bit surface, event by event: dense random streams on a small sensor
// with gaps that move the base (and age cells out), a step back in time
// (the switch to 64 bits), and parameters beyond the compact span.
struct StreamCase {
  const char* name;
  Micros big_gap;        // added now and then: moves the base
  bool step_back;        // one event goes back in time mid-stream
  Micros max_age_us;     // neighbourhood age
  int window = 5;        // neighbourhood_size (5: the branch-free 5 x 5 path inside the image)
};

void expect_same_as_definition(const StreamCase& c, std::uint32_t seed) {
  const SensorSize s{23, 17};
  Params params;
  params.neighbourhood_max_age_us = c.max_age_us;
  params.neighbourhood_size = c.window;
  params.neighbourhood_min_count = 2;
  params.refractory_same_us = 300;
  params.refractory_opposite_us = 100;
  SaeFilter fast(s, params);
  Surface sae(s);
  const FilterParams fp = FilterParams::from(params);
  std::mt19937_64 rng(seed);
  Micros t = static_cast<Micros>(rng() % 100000) - 50000;
  std::uint64_t passed = 0, mismatches = 0;
  const int n = 60000;
  for (int i = 0; i < n; ++i) {
    t += static_cast<Micros>(rng() % 40);
    if (c.big_gap > 0 && rng() % 5000 == 0) t += c.big_gap + static_cast<Micros>(rng() % 1000);
    Micros et = t;
    if (c.step_back && i == n / 2) et = t - (Micros{1} << 31);
    const Event e{et, static_cast<std::uint16_t>(rng() % s.width), static_cast<std::uint16_t>(rng() % s.height),
                  static_cast<std::uint8_t>(rng() % 2)};
    const bool want = filter_verdict(sae, e, fp);
    sae.set(e.p, e.x, e.y, e.t);
    const bool got = fast.process(e);
    mismatches += want != got;
    passed += want;
  }
  EXPECT_EQ(mismatches, 0u) << c.name;
  EXPECT_GT(passed, n / 20u) << c.name << ": a stream that passes nothing proves little";
  if (c.max_age_us < SaeFilter::kSpan) {  // with huge ages nearly all pass
    EXPECT_LT(passed, n - n / 20u) << c.name;
  }
}

TEST(SaeFilter, CompactSurfaceGivesTheDefinitionsVerdicts) {
  const StreamCase cases[] = {
      {"plain", 0, false, 2000},
      {"base moves", SaeFilter::kSpan / 3, false, 2000},
      {"gaps beyond the span", 3 * SaeFilter::kSpan, false, 2000},
      {"back in time", SaeFilter::kSpan / 3, true, 2000},
      {"age beyond the span", SaeFilter::kSpan / 3, false, SaeFilter::kSpan + 5},
      {"3 x 3 window", SaeFilter::kSpan / 3, false, 2000, 3},
      {"7 x 7 window", SaeFilter::kSpan / 3, false, 2000, 7},
  };
  for (const StreamCase& c : cases) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) expect_same_as_definition(c, seed);
  }
}

}  // namespace
}  // namespace pltrack
