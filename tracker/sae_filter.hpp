// Spec §3: refractory + neighbourhood filter on the surfaces of active events.
// The verdict depends only on the raw stream, never on the tracking state.
#pragma once

#include "core/events.hpp"
#include "tracker/params.hpp"
#include "tracker/surface.hpp"

namespace pltrack {

struct FilterParams {
  Micros refractory_same_us;
  Micros refractory_opposite_us;
  int radius;  // (window - 1) / 2
  Micros max_age_us;
  int min_count;
  static FilterParams from(const Params& p) {
    return {p.refractory_same_us, p.refractory_opposite_us, (p.neighbourhood_size - 1) / 2, p.neighbourhood_max_age_us,
            p.neighbourhood_min_count};
  }
};

// The verdict for e against the surfaces as they were before e (e's own cell
// is excluded from the neighbourhood, so its write does not matter).
bool filter_verdict(const Surface& sae, const Event& e, const FilterParams& fp);

// The stateful filter: verdict, then every event writes its cell.
class SaeFilter {
 public:
  SaeFilter(SensorSize size, const Params& params) : sae_(size), fp_(FilterParams::from(params)) {}
  bool process(const Event& e) {
    const bool pass = filter_verdict(sae_, e, fp_);
    sae_.set(e.p, e.x, e.y, e.t);
    return pass;
  }
  const Surface& surface() const { return sae_; }

 private:
  Surface sae_;
  FilterParams fp_;
};

}  // namespace pltrack
