#include "tracker/sae_filter.hpp"

#include <algorithm>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace pltrack {

// Written for speed, equal to the spec's wording: a neighbour counts when
// e.t - t_cell <= max_age, i.e. t_cell >= e.t - max_age (exact: no time is
// near the int64 limits, kNever included). The window is counted without
// branches, e's own cell is taken back out afterwards, and the count stops
// at the first row that reaches min_count (it never decreases).
bool filter_verdict(const Surface& sae, const Event& e, const FilterParams& fp) {
  const int p = e.p;
  const SensorSize& s = sae.size();
  const std::size_t width = static_cast<std::size_t>(s.width);
  const std::size_t centre = static_cast<std::size_t>(e.y) * width + e.x;
  const Micros* plane = sae.plane(p);
  if (e.t - plane[centre] < fp.refractory_same_us) return false;
  if (e.t - sae.plane(1 - p)[centre] < fp.refractory_opposite_us) return false;
  const Micros oldest = e.t - fp.max_age_us;
  const int x0 = std::max(0, e.x - fp.radius), x1 = std::min(s.width - 1, e.x + fp.radius);
  const int y0 = std::max(0, e.y - fp.radius), y1 = std::min(s.height - 1, e.y + fp.radius);
  const int need = fp.min_count + (plane[centre] >= oldest ? 1 : 0);
  int count = 0;
  for (int y = y0; y <= y1; ++y) {
    const Micros* row = plane + static_cast<std::size_t>(y) * width;
    for (int x = x0; x <= x1; ++x) count += row[x] >= oldest ? 1 : 0;
    if (count >= need) return true;
  }
  return false;
}

SaeFilter::SaeFilter(SensorSize size, const Params& params)
    : size_(size), width_(static_cast<std::size_t>(size.width)),
      plane_size_(static_cast<std::size_t>(size.width) * size.height), fp_(FilterParams::from(params)),
      cells_(2 * plane_size_, kOld) {
  // Ages of kSpan and more must fail every test, as never does.
  auto fits = [](Micros v) { return v >= 0 && v < kSpan; };
  if (!fits(fp_.refractory_same_us) || !fits(fp_.refractory_opposite_us) || !fits(fp_.max_age_us)) widen();
}

// Cells >= oldest among the 5 x 5 cells from `top_left` (rows width_ apart).
// SSE2 (every x86-64) compares the first four cells of a row at once; the
// portable loop gives the same count (and is left to auto-vectorisation).
inline int SaeFilter::count_5x5(const std::int32_t* row, std::int32_t oldest) const {
  int count = 0;
#ifdef __SSE2__
  // v >= oldest  <=>  v > oldest - 1 (oldest > -kSpan, so no overflow).
  const __m128i below = _mm_set1_epi32(oldest - 1);
  __m128i acc = _mm_setzero_si128();
  for (int y = 0; y < 5; ++y, row += width_) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row));
    acc = _mm_sub_epi32(acc, _mm_cmpgt_epi32(v, below));  // a true lane is -1
    count += row[4] >= oldest ? 1 : 0;
  }
  acc = _mm_add_epi32(acc, _mm_shuffle_epi32(acc, 0x4E));  // lanes 2 3 0 1
  acc = _mm_add_epi32(acc, _mm_shuffle_epi32(acc, 0xB1));  // lanes 1 0 3 2
  count += _mm_cvtsi128_si32(acc);
#else
  for (int y = 0; y < 5; ++y, row += width_) {
    for (int x = 0; x < 5; ++x) count += row[x] >= oldest ? 1 : 0;
  }
#endif
  return count;
}

// Both refractory tests (spec §3), without a branch.
inline bool SaeFilter::rested(std::size_t c, const Event& e, std::int32_t d) const {
  return (Micros{d} - plane(e.p)[c] >= fp_.refractory_same_us) &
         (Micros{d} - plane(1 - e.p)[c] >= fp_.refractory_opposite_us);
}

// The same tests as filter_verdict, on d = e.t - base and cells v = t - base:
// e.t - t < r  <=>  d - v < r, and e.t - t <= max_age  <=>  v >= d - max_age.
//
// The usual 5 x 5 window inside the image takes no branch on the data: the
// refractory tests fail for about 40 % of a flight's events in no pattern a
// predictor can learn, and the mispredicted early exit cost more than the
// window's loads it saved (BM_Filter on the flight: 74 -> 104 M events/s, same run).
bool SaeFilter::verdict(std::size_t c, const Event& e, std::int32_t d) const {
  if (fp_.radius != 2 || e.x < 2 || e.y < 2 || e.x + 2 >= size_.width || e.y + 2 >= size_.height) {
    return verdict_any(c, e, d);
  }
  const std::int32_t* same = plane(e.p);
  const auto oldest = static_cast<std::int32_t>(d - fp_.max_age_us);  // >= -kSpan: no overflow
  const int need = fp_.min_count + (same[c] >= oldest ? 1 : 0);
  return rested(c, e, d) & (count_5x5(same + c - 2 * width_ - 2, oldest) >= need);
}

// Any window size, clipped at the image border (out of line, so that the
// usual case above stays small).
[[gnu::noinline]] bool SaeFilter::verdict_any(std::size_t c, const Event& e, std::int32_t d) const {
  if (!rested(c, e, d)) return false;
  const std::int32_t* same = plane(e.p);
  const auto oldest = static_cast<std::int32_t>(d - fp_.max_age_us);
  const int need = fp_.min_count + (same[c] >= oldest ? 1 : 0);
  const int r = fp_.radius;
  const int x0 = std::max(0, e.x - r), x1 = std::min(size_.width - 1, e.x + r);
  const int y0 = std::max(0, e.y - r), y1 = std::min(size_.height - 1, e.y + r);
  int count = 0;
  for (int y = y0; y <= y1; ++y) {
    const std::int32_t* row = same + static_cast<std::size_t>(y) * width_;
    for (int x = x0; x <= x1; ++x) count += row[x] >= oldest ? 1 : 0;
  }
  return count >= need;
}

bool SaeFilter::process_slow(const Event& e) {
  if (!wide_) {
    if (!fast_) {  // the first event sets the base
      fast_ = true;
      base_ = e.t;
      return process(e);
    }
    if (e.t >= base_) {  // kSpan or more past the base
      rebase(e.t);
      return process(e);
    }
    widen();  // back in time before the base: not representable
  }
  const bool pass = filter_verdict(wide_sae_, e, fp_);
  wide_sae_.set(e.p, e.x, e.y, e.t);
  return pass;
}

void SaeFilter::rebase(Micros new_base) {
  const Micros shift = new_base - base_;
  for (std::int32_t& v : cells_) {
    const Micros moved = v == kOld ? Micros{kOld} : Micros{v} - shift;
    v = moved < -kSpan ? kOld : static_cast<std::int32_t>(moved);
  }
  base_ = new_base;
}

void SaeFilter::widen() {
  wide_sae_ = surface();
  wide_ = true;
  fast_ = false;
  cells_ = {};
}

Surface SaeFilter::surface() const {
  if (wide_) return wide_sae_;
  Surface s(size_);
  for (int p = 0; p < 2; ++p) {
    for (int y = 0; y < size_.height; ++y) {
      for (int x = 0; x < size_.width; ++x) {
        const std::int32_t v = plane(p)[static_cast<std::size_t>(y) * width_ + x];
        if (v != kOld) s.set(p, x, y, base_ + v);
      }
    }
  }
  return s;
}

}  // namespace pltrack
