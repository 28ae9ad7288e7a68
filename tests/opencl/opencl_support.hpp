// Test support for the OpenCL backend: the device (tests fail, never skip,
// without one) and the reference match loop written out with the reference
// distance functions. The stream generator and the summary reading are
// shared with the other backends (tests/support/synth.hpp).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "host/runtime.hpp"
#include "tests/support/synth.hpp"
#include "core/events.hpp"
#include "tracker/match.hpp"
#include "tracker/objects.hpp"

namespace pltrack::test {

// One runtime per test process (program built once). A missing device is
// a failure: CI installs PoCL, and a silent skip would hide a broken setup.
inline std::shared_ptr<const opencl::Runtime> ocl_runtime(std::string* error = nullptr) {
  static std::shared_ptr<const opencl::Runtime> rt;
  static std::string err;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      rt = std::make_shared<opencl::Runtime>();
    } catch (const std::exception& e) {
      err = e.what();
    }
  }
  if (error) *error = err;
  return rt;
}

#define PLTRACK_REQUIRE_OPENCL(rt)                                                             \
  std::string rt##_error;                                                                      \
  const auto rt = ::pltrack::test::ocl_runtime(&rt##_error);                                   \
  ASSERT_TRUE(rt) << "no usable OpenCL device (install pocl-opencl-icd): " << rt##_error

// The reference match step over plain vectors (what match_event does over a
// TrackerCore): lines in index order, stop at two; clusters only without a line.
struct RefVerdict {
  int line_matches = 0;
  int line = -1;
  std::vector<int> clusters;
};

inline RefVerdict reference_verdict(const std::vector<Line>& lines, const std::vector<Cluster>& clusters, const Event& e,
                                    double line_distance, double cluster_distance) {
  RefVerdict v;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!line_matches(lines[i].geom, e.x, e.y, e.t, line_distance)) continue;
    if (++v.line_matches == 1) v.line = static_cast<int>(i);
    if (v.line_matches == 2) return v;
  }
  if (v.line_matches == 1) return v;
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    if (clusters[i].alive && cluster_matches(clusters[i].geom, e.x, e.y, cluster_distance)) {
      v.clusters.push_back(static_cast<int>(i));
    }
  }
  return v;
}

}  // namespace pltrack::test
