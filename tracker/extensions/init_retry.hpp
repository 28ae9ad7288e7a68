// Extension init_retry_us (parameters init_retry_us, init_retry_max_flank):
// an INITIALIZING line that fails the tests at the end of its period (§8.2;
// mostly a connected run short of init_min_length_px: a slow segment fires
// too few events within the 50 ms cleanup age, or a crossing cuts its run)
// but whose sparser flank (flanks.hpp) held at most init_retry_max_flank
// events per event of its own (no texture beside it) stays INITIALIZING and
// is tested again at every check, up to init_retry_us after its period,
// instead of being deleted. 0: off.
#pragma once

#include "tracker/extensions/flanks.hpp"
#include "tracker/params.hpp"

namespace pltrack {

inline bool retries_initialization(const Line& l, Micros now, const Params& p) {
  return p.init_retry_us > 0 && now - l.promotion_t < p.init_period_us + p.init_retry_us &&
         !sparser_flank_above(l, p.init_retry_max_flank);
}

}  // namespace pltrack
