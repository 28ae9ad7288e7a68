// The live run's delay figures come from a bounded histogram: its median
// and p99 are within 1 % of the exact nearest-rank values, whatever the
// number of samples, and it never grows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pipeline/delay_histogram.hpp"

namespace pltrack::test {
namespace {

double nearest_rank(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1];
}

TEST(DelayHistogram, QuantilesWithinOnePercentOfTheSamples) {
  std::mt19937 rng(7);
  std::lognormal_distribution<double> delay(std::log(2e-4), 1.5);  // around 0.2 ms, a long tail
  for (const std::size_t n : {1u, 2u, 3u, 100u, 100000u}) {
    SCOPED_TRACE(n);
    DelayHistogram h;
    std::vector<double> v;
    for (std::size_t i = 0; i < n; ++i) {
      v.push_back(delay(rng));
      h.add(v.back());
    }
    EXPECT_EQ(h.count(), n);
    for (const double q : {0.5, 0.99, 1.0}) {
      const double want = nearest_rank(v, q);
      EXPECT_NEAR(h.quantile(q), want, want * 0.0101) << "q " << q;
    }
  }
}

TEST(DelayHistogram, OutOfRangeAndEmpty) {
  DelayHistogram h;
  EXPECT_EQ(h.quantile(0.5), 0.0);
  h.add(0.0);
  h.add(-1.0);
  h.add(1e6);  // beyond 1000 s: the last bin
  EXPECT_LT(h.quantile(0.5), 1.1e-6);
  EXPECT_GT(h.quantile(1.0), 900.0);
  static_assert(sizeof(DelayHistogram) < 10000, "bounded: a fixed array, no samples kept");
}

}  // namespace
}  // namespace pltrack::test
