// The helpers' match verdicts packed for the committer (tbb_backend.cpp):
// it reads them out of the other core's cache, so they are small.
#pragma once

#include <cstdint>
#include <limits>

#include "tbb/match_grid.hpp"

namespace pltrack {

// One event's packed verdict.
using VerdictCode = std::int16_t;

// A SnapVerdict in 2 bytes, for what nearly every event gets: one line
// (its index, >= 0), nothing, two or more lines, or one cluster. Several
// clusters, and indices beyond the code's range, are not packed: the
// committer matches such an event again.
namespace VerdictCodes {
constexpr std::int32_t kNothing = -1;
constexpr std::int32_t kLines = -2;        // two or more lines: dropped
constexpr std::int32_t kFirstCluster = -3;  // -3 - j: cluster j alone
constexpr std::int32_t kRematch = std::numeric_limits<VerdictCode>::min();
constexpr std::int32_t kMaxLine = std::numeric_limits<VerdictCode>::max();
constexpr std::int32_t kMaxCluster = kFirstCluster - (kRematch + 1);

inline VerdictCode pack(const SnapVerdict& v) {
  std::int32_t code = kRematch;
  if (v.line_matches == 1) {
    if (v.line <= kMaxLine) code = v.line;
  } else if (v.line_matches >= 2) {
    code = kLines;
  } else if (v.n_clusters == 0) {
    code = kNothing;
  } else if (v.n_clusters == 1 && v.clusters[0] <= kMaxCluster) {
    code = kFirstCluster - v.clusters[0];
  }
  return static_cast<VerdictCode>(code);
}

// false for kRematch.
inline bool unpack(VerdictCode packed, SnapVerdict& v) {
  const std::int32_t code = packed;
  v.line = -1;
  v.line_matches = 0;
  v.n_clusters = 0;
  if (code >= 0) {
    v.line = code;
    v.line_matches = 1;
  } else if (code == kLines) {
    v.line_matches = 2;
  } else if (code <= kFirstCluster && code != kRematch) {
    v.clusters[0] = kFirstCluster - code;
    v.n_clusters = 1;
  } else if (code != kNothing) {
    return false;
  }
  return true;
}
}  // namespace VerdictCodes

}  // namespace pltrack
