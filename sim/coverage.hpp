// Antialiasing of thin bands: how much of a pixel's footprint a band covers.
#pragma once

namespace pltrack::sim {

// Fraction of [c - h, c + h] that lies inside [-r, r] (h > 0): the coverage
// of a band of half-width r, centred at 0, seen by a box footprint of
// half-width h centred at c.
inline double box_overlap(double c, double r, double h) {
  const double lo = c - h > -r ? c - h : -r;
  const double hi = c + h < r ? c + h : r;
  return hi > lo ? (hi - lo) / (2 * h) : 0.0;
}

}  // namespace pltrack::sim
