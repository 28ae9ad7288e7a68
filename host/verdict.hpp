// Turning kernel results into the MatchVerdict of one filtered event: sure
// kernel verdicts are taken as they are, borderline ones and overflowed lists
// are decided by the reference double functions (tracker/match.hpp), and
// objects no kernel result covers are tested on the host. A pure helper, so
// that tests can check it against the reference loop directly.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "kernels/shared_types.h"
#include "tracker/objects.hpp"
#include "tracker/tracker_core.hpp"

namespace pltrack::opencl {

class VerdictBuilder {
 public:
  VerdictBuilder(const std::vector<Line>& lines, const std::vector<Cluster>& clusters, const Event& e,
                 double line_distance, double cluster_distance, std::vector<int>& cluster_storage)
      : lines_(lines), clusters_(clusters), e_(e), ex_(e.x), ey_(e.y), line_distance_(line_distance),
        cluster_distance_(cluster_distance), list_(cluster_storage) {
    list_.clear();
  }

  // Lines [lo, hi) as one kernel result r classified them.
  void kernel_lines(const PlMatchOut& r, int lo, int hi) {
    if (nl_ >= 2) return;
    if (r.nl >= 2) {
      nl_ = 2;
      return;
    }
    if (r.nbl > PL_MAX_BORDER_LINES) {  // list overflow: the host re-tests the whole range
      confirmed_ = overflowed_ = true;
      for (int j = lo; j < hi && nl_ < 2; ++j) {
        ++confirm_tests_;
        if (line_test(j)) count_line(j);
      }
      return;
    }
    if (r.nl == 1) count_line(r.l0);
    for (int q = 0; q < r.nbl && nl_ < 2; ++q) {
      confirmed_ = true;
      ++confirm_tests_;
      if (line_test(r.bl[q])) count_line(r.bl[q]);
    }
  }

  // A line no kernel result covers (created inside the microbatch).
  void host_line(int j) {
    if (nl_ >= 2) return;
    tested_new_ = true;
    ++new_tests_;
    if (line_test(j)) count_line(j);
  }

  // At least one line matches: the clusters do not matter.
  bool lines_decided() const { return nl_ >= 1; }

  // Clusters [lo, hi) as one kernel result r classified them (r.nl must be 0).
  void kernel_clusters(const PlMatchOut& r, int lo, int hi) {
    if (r.nc < 0) throw std::logic_error("VerdictBuilder: the kernel skipped the clusters of an event without lines");
    if (r.nc > PL_MAX_CLUSTERS) {
      confirmed_ = overflowed_ = true;
      for (int j = lo; j < hi; ++j) {
        if (!alive(j)) continue;
        ++confirm_tests_;
        if (cluster_test(j)) list_.push_back(j);
      }
      return;
    }
    for (int q = 0; q < r.nc; ++q) {
      const int j = r.c[q];
      if (!alive(j)) continue;  // merged, promoted or discarded earlier in this microbatch
      if ((r.cborder >> q) & 1u) {
        confirmed_ = true;
        ++confirm_tests_;
        if (!cluster_test(j)) continue;
      }
      list_.push_back(j);
    }
  }

  // A cluster no kernel result covers. Calls must come in ascending index
  // order, after every kernel_clusters() of lower ranges.
  void host_cluster(int j) {
    if (!alive(j)) return;
    tested_new_ = true;
    ++new_tests_;
    if (cluster_test(j)) list_.push_back(j);
  }

  MatchVerdict verdict() const {
    MatchVerdict v;
    if (nl_ >= 1) {
      v.line_matches = nl_ >= 2 ? 2 : 1;
      v.line = line_;
      return v;
    }
    v.clusters = list_.data();
    v.n_clusters = static_cast<int>(list_.size());
    return v;
  }

  bool confirmed() const { return confirmed_; }      // a borderline or overflowed kernel verdict was decided here
  bool overflowed() const { return overflowed_; }
  bool tested_new() const { return tested_new_; }    // an object no kernel covers was tested here
  std::uint64_t confirm_tests() const { return confirm_tests_; }
  std::uint64_t new_tests() const { return new_tests_; }

 private:
  bool line_test(int j) const {
    return line_matches(lines_[static_cast<std::size_t>(j)].geom, ex_, ey_, e_.t, line_distance_);
  }
  bool cluster_test(int j) const {
    return cluster_matches(clusters_[static_cast<std::size_t>(j)].geom, ex_, ey_, cluster_distance_);
  }
  bool alive(int j) const { return clusters_[static_cast<std::size_t>(j)].alive; }
  void count_line(int j) {
    if (++nl_ == 1) line_ = j;
  }

  const std::vector<Line>& lines_;
  const std::vector<Cluster>& clusters_;
  Event e_;
  double ex_, ey_;
  double line_distance_, cluster_distance_;
  std::vector<int>& list_;
  int nl_ = 0, line_ = -1;
  bool confirmed_ = false, overflowed_ = false, tested_new_ = false;
  std::uint64_t confirm_tests_ = 0, new_tests_ = 0;
};

}  // namespace pltrack::opencl
