#include "sim/motion.hpp"

#include <algorithm>
#include <stdexcept>

namespace pltrack::sim {

void Curve::add(double t, double value, double slope) {
  if (!keys_.empty() && !(t > keys_.back().t)) throw std::invalid_argument("Curve::add: key times must increase");
  keys_.push_back({t, value, slope});
}

std::size_t Curve::segment(double t) const {
  // Index i of the segment [keys_[i], keys_[i+1]] that holds t.
  auto it = std::upper_bound(keys_.begin(), keys_.end(), t, [](double v, const Key& k) { return v < k.t; });
  return static_cast<std::size_t>(it - keys_.begin()) - 1;
}

double Curve::value(double t) const {
  if (keys_.empty()) return 0.0;
  if (t <= keys_.front().t) return keys_.front().value;
  if (t >= keys_.back().t) return keys_.back().value;
  const std::size_t i = segment(t);
  const Key& a = keys_[i];
  const Key& b = keys_[i + 1];
  const double h = b.t - a.t;
  const double s = (t - a.t) / h;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  return h00 * a.value + h10 * h * a.slope + h01 * b.value + h11 * h * b.slope;
}

double Curve::slope(double t) const {
  if (keys_.size() < 2 || t <= keys_.front().t || t >= keys_.back().t) return 0.0;
  const std::size_t i = segment(t);
  const Key& a = keys_[i];
  const Key& b = keys_[i + 1];
  const double h = b.t - a.t;
  const double s = (t - a.t) / h;
  const double s2 = s * s;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  return (d00 * a.value + d01 * b.value) / h + d10 * a.slope + d11 * b.slope;
}

}  // namespace pltrack::sim
