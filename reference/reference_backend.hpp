// The reference backend: every verdict computed by the scalar rule
// functions, event after event. Single-threaded, the oracle.
#pragma once

#include <cstdint>
#include <vector>

#include "reference/match_index.hpp"
#include "tracker/backend.hpp"
#include "tracker/sae_filter.hpp"

namespace pltrack {

// The match step for one filtered event against the current state: every
// line (§4), and when no line matches, every live cluster (§5).
// `matches` receives the matching cluster indices.
MatchVerdict match_event(const TrackerCore& core, const Event& e, std::vector<int>& matches);

class ReferenceBackend final : public Backend {
 public:
  ReferenceBackend(SensorSize sensor, const Params& params) : filter_(sensor, params), index_(sensor) {}
  std::string name() const override { return "reference"; }
  void process(const EventBatch& events, std::size_t begin, std::size_t end, TrackerCore& core) override;
  // The filter's state (the opencl backend hands it to the device when it takes over).
  const SaeFilter& filter() const { return filter_; }

 private:
  SaeFilter filter_;
  MatchIndex index_;  // gives match_event's verdicts without scanning every object
  std::vector<int> cluster_matches_;
  std::vector<std::uint8_t> passed_;  // filter verdicts of the current microbatch
};

}  // namespace pltrack
