// Exact running sums of (x, y, t) over a set of events.
//
// x, y are integer pixels and t integer microseconds (relative to an origin),
// so every sum, and every covariance numerator n*S_ij - S_i*S_j, is an exact
// integer in 128 bits. Adding and removing events is therefore exact and
// order-independent: a fit depends only on the set of events, never on the
// order they arrived or left in, and costs O(1) instead of a pass over them.
#pragma once

#include <cstdint>

#include "core/events.hpp"

namespace pltrack {

struct Moments {
  using Wide = __int128;
  std::int64_t n = 0;
  Wide sx = 0, sy = 0, st = 0;
  Wide sxx = 0, sxy = 0, sxt = 0, syy = 0, syt = 0, stt = 0;

  void add(int x, int y, Micros dt) { accumulate(x, y, dt, 1); }
  void remove(int x, int y, Micros dt) { accumulate(x, y, dt, -1); }
  void add(const Moments& o) {
    n += o.n;
    sx += o.sx;
    sy += o.sy;
    st += o.st;
    sxx += o.sxx;
    sxy += o.sxy;
    sxt += o.sxt;
    syy += o.syy;
    syt += o.syt;
    stt += o.stt;
  }
  // Takes the sums of o out (o's events, if all of them are here).
  void remove(const Moments& o) {
    n -= o.n;
    sx -= o.sx;
    sy -= o.sy;
    st -= o.st;
    sxx -= o.sxx;
    sxy -= o.sxy;
    sxt -= o.sxt;
    syy -= o.syy;
    syt -= o.syt;
    stt -= o.stt;
  }

 private:
  // The same sums as with every term widened to 128 bits, for less work:
  // products of two coordinates fit 64 bits (|x|, |y| < 2^31), and the
  // products with t are 64 x 64 -> 128-bit multiplications (one instruction
  // on x86-64 and aarch64) instead of 128 x 128 ones with a sign factor.
  void accumulate(int x, int y, Micros dt, int sign) {
    const std::int64_t X = x, Y = y;
    const Wide XT = Wide{X} * dt, YT = Wide{Y} * dt, TT = Wide{dt} * dt;
    if (sign > 0) {
      ++n;
      sx += X;
      sy += Y;
      st += dt;
      sxx += X * X;
      sxy += X * Y;
      sxt += XT;
      syy += Y * Y;
      syt += YT;
      stt += TT;
    } else {
      --n;
      sx -= X;
      sy -= Y;
      st -= dt;
      sxx -= X * X;
      sxy -= X * Y;
      sxt -= XT;
      syy -= Y * Y;
      syt -= YT;
      stt -= TT;
    }
  }
};

// The sums of a run of events of a set (int16 pixels, as PointEvent holds
// them), for adding or removing the run at once. Integer sums are exact in
// any grouping, so m.add(sums()) / m.remove(sums()) equal adding / removing
// the events one by one. The sums of pixels and their products stay in 64
// bits (each term is below 2^30 in size; the caller flushes before 2^32
// terms), the sums with t in 128, so a term costs fewer instructions and no
// read-modify-write of the set's own sums.
class RunMoments {
 public:
  static constexpr std::int64_t kMaxTerms = std::int64_t{1} << 32;

  void add(std::int16_t x, std::int16_t y, Micros dt) {
    const std::int64_t X = x, Y = y;
    ++n_;
    sx_ += X;
    sy_ += Y;
    sxx_ += X * X;
    sxy_ += X * Y;
    syy_ += Y * Y;
    st_ += dt;
    sxt_ += Moments::Wide{X} * dt;
    syt_ += Moments::Wide{Y} * dt;
    stt_ += Moments::Wide{dt} * dt;
  }
  bool full() const { return n_ >= kMaxTerms; }
  Moments sums() const {
    Moments m;
    m.n = n_;
    m.sx = sx_;
    m.sy = sy_;
    m.st = st_;
    m.sxx = sxx_;
    m.sxy = sxy_;
    m.sxt = sxt_;
    m.syy = syy_;
    m.syt = syt_;
    m.stt = stt_;
    return m;
  }

 private:
  std::int64_t n_ = 0, sx_ = 0, sy_ = 0, sxx_ = 0, sxy_ = 0, syy_ = 0;
  Moments::Wide st_ = 0, sxt_ = 0, syt_ = 0, stt_ = 0;
};

}  // namespace pltrack
