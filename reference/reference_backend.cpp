#include "reference/reference_backend.hpp"

namespace pltrack {

MatchVerdict match_event(const TrackerCore& core, const Event& e, std::vector<int>& matches) {
  MatchVerdict v;
  const double ex = e.x, ey = e.y;
  const auto& lines = core.lines();
  const double max_line_distance = core.params().line_add_distance_px;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!line_matches(lines[i].geom, ex, ey, e.t, max_line_distance)) continue;
    if (++v.line_matches == 1) v.line = static_cast<int>(i);
    if (v.line_matches == 2) return v;  // ambiguous; clusters are not needed
  }
  if (v.line_matches == 1) return v;
  matches.clear();
  const auto& clusters = core.clusters();
  const double max_cluster_distance = core.params().cluster_add_distance_px;
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    if (clusters[i].alive && cluster_matches(clusters[i].geom, ex, ey, max_cluster_distance)) {
      matches.push_back(static_cast<int>(i));
    }
  }
  v.clusters = matches.data();
  v.n_clusters = static_cast<int>(matches.size());
  return v;
}

void ReferenceBackend::process(const EventBatch& events, std::size_t begin, std::size_t end, TrackerCore& core) {
  // The filter first, over the whole microbatch (its verdicts depend only on
  // the raw stream): a tight loop that keeps the filter's surface in cache
  // and leaves the branchy commit loop below to the branch predictor.
  passed_.resize(end - begin);
  for (std::size_t i = begin; i < end; ++i) passed_[i - begin] = filter_.process(events[i]);
  index_.commit(events, begin, end, passed_.data(), core, cluster_matches_);
}

}  // namespace pltrack
