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

 private:
  void accumulate(int x, int y, Micros dt, int sign) {
    const Wide X = x, Y = y, T = dt;
    n += sign;
    sx += sign * X;
    sy += sign * Y;
    st += sign * T;
    sxx += sign * X * X;
    sxy += sign * X * Y;
    sxt += sign * X * T;
    syy += sign * Y * Y;
    syt += sign * Y * T;
    stt += sign * T * T;
  }
};

}  // namespace pltrack
