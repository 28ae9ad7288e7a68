// The 2-byte verdict codes the helpers publish: every verdict the committer
// may take as packed comes back unchanged, and what does not fit (several
// clusters, an index beyond the code's range) is marked for rematching
// instead of being cut to another index.
#include <gtest/gtest.h>

#include "tbb/verdict_code.hpp"

namespace pltrack {
namespace {

SnapVerdict lines(int first, int count) {
  SnapVerdict v;
  v.line = first;
  v.line_matches = static_cast<std::int16_t>(count);
  return v;
}

SnapVerdict clusters(std::initializer_list<int> js) {
  SnapVerdict v;
  for (const int j : js) {
    if (v.n_clusters < SnapVerdict::kInline) v.clusters[v.n_clusters] = j;
    ++v.n_clusters;
  }
  return v;
}

// unpack(pack(v)) as the committer would use it; false if it must rematch.
bool round_trip(const SnapVerdict& v, SnapVerdict& out) { return VerdictCodes::unpack(VerdictCodes::pack(v), out); }

TEST(VerdictCode, OneLineKeepsItsIndexUpToTheCodesRange) {
  for (const int j : {0, 1, 63, 1000, 32766, 32767}) {
    SnapVerdict out;
    ASSERT_TRUE(round_trip(lines(j, 1), out)) << j;
    EXPECT_EQ(out.line_matches, 1);
    EXPECT_EQ(out.line, j);
  }
  for (const int j : {32768, 40000, 1 << 20}) {
    SnapVerdict out;
    EXPECT_FALSE(round_trip(lines(j, 1), out)) << j << " must be rematched, not wrapped";
  }
}

TEST(VerdictCode, TwoLinesAndNothingAreKept) {
  SnapVerdict out;
  ASSERT_TRUE(round_trip(lines(40000, 2), out));  // the index does not matter: dropped
  EXPECT_EQ(out.line_matches, 2);
  ASSERT_TRUE(round_trip(SnapVerdict{}, out));
  EXPECT_EQ(out.line_matches, 0);
  EXPECT_EQ(out.n_clusters, 0);
}

TEST(VerdictCode, OneClusterKeepsItsIndexUpToTheCodesRange) {
  for (const int j : {0, 1, 500, VerdictCodes::kMaxCluster - 1, VerdictCodes::kMaxCluster}) {
    SnapVerdict out;
    ASSERT_TRUE(round_trip(clusters({j}), out)) << j;
    EXPECT_EQ(out.line_matches, 0);
    ASSERT_EQ(out.n_clusters, 1);
    EXPECT_EQ(out.clusters[0], j);
  }
  EXPECT_EQ(VerdictCodes::kMaxCluster, 32764);
  for (const int j : {VerdictCodes::kMaxCluster + 1, 32767, 32768, 100000}) {
    SnapVerdict out;
    EXPECT_FALSE(round_trip(clusters({j}), out)) << j << " must be rematched, not wrapped";
  }
}

TEST(VerdictCode, SeveralClustersAreRematched) {
  SnapVerdict out;
  EXPECT_FALSE(round_trip(clusters({3, 9}), out));
  EXPECT_FALSE(round_trip(clusters({1, 2, 3, 4, 5, 6, 7, 8}), out));  // more than kInline
}

TEST(VerdictCode, EveryCodeDecodesToOneVerdictOrRematch) {
  // No two verdicts share a code, and kRematch is nobody's: every one of
  // the 65536 codes unpacks to a verdict that packs to the same code.
  int kept = 0;
  for (int c = -32768; c <= 32767; ++c) {
    SnapVerdict v;
    if (!VerdictCodes::unpack(static_cast<VerdictCode>(c), v)) {
      EXPECT_EQ(c, VerdictCodes::kRematch);
      continue;
    }
    ++kept;
    EXPECT_EQ(VerdictCodes::pack(v), static_cast<VerdictCode>(c)) << c;
  }
  EXPECT_EQ(kept, 65535);
}

}  // namespace
}  // namespace pltrack
