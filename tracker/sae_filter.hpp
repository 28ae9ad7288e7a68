// Spec §3: refractory + neighbourhood filter on the surfaces of active events.
// The verdict depends only on the raw stream, never on the tracking state.
#pragma once

#include <cstdint>
#include <vector>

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
// is excluded from the neighbourhood, so its write does not matter). This is
// the definition; SaeFilter computes the same on a compact surface.
bool filter_verdict(const Surface& sae, const Event& e, const FilterParams& fp);

// The stateful filter: verdict, then every event writes its cell.
//
// For speed the surface holds 32-bit times relative to a base that follows
// the stream (half the memory of 64-bit times, so more of it stays in cache):
// each cell is t - base, or kOld. The base moves up when the stream gets
// kSpan past it, and cells then more than kSpan old become kOld. Every age
// the filter compares is below kSpan (checked at construction), and a kOld
// cell is at least kSpan old, so each comparison comes out as on the 64-bit
// surface. A stream that goes back in time before the base, or parameters
// beyond kSpan, switch to the 64-bit surface and filter_verdict.
class SaeFilter {
 public:
  SaeFilter(SensorSize size, const Params& params);
  bool process(const Event& e) {
    const Micros d = e.t - base_;
    if (!fast_ || d < 0 || d >= kSpan) return process_slow(e);
    const std::size_t c = static_cast<std::size_t>(e.y) * width_ + e.x;
    const bool pass = verdict(c, e, static_cast<std::int32_t>(d));
    plane(e.p)[c] = static_cast<std::int32_t>(d);
    return pass;
  }
  // The surface as filter_verdict reads it (cells older than kSpan read as never).
  Surface surface() const;

  static constexpr Micros kSpan = Micros{1} << 30;  // about 17.9 minutes
  static constexpr std::int32_t kOld = INT32_MIN;

 private:
  std::int32_t* plane(int p) { return cells_.data() + static_cast<std::size_t>(p) * plane_size_; }
  const std::int32_t* plane(int p) const { return cells_.data() + static_cast<std::size_t>(p) * plane_size_; }
  bool verdict(std::size_t centre, const Event& e, std::int32_t d) const;
  bool verdict_any(std::size_t centre, const Event& e, std::int32_t d) const;
  bool rested(std::size_t centre, const Event& e, std::int32_t d) const;
  int count_5x5(const std::int32_t* top_left, std::int32_t oldest) const;
  bool process_slow(const Event& e);
  void rebase(Micros new_base);
  void widen();

  SensorSize size_;
  std::size_t width_, plane_size_;
  FilterParams fp_;
  bool fast_ = false;  // started on the compact surface (base set)
  bool wide_ = false;  // on the 64-bit surface for good
  Micros base_ = 0;
  std::vector<std::int32_t> cells_;  // two planes, polarity 0 then 1
  Surface wide_sae_{SensorSize{0, 0}};
};

}  // namespace pltrack
