#include "tracker/geometry.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace pltrack {
namespace {

// Sample covariance entry (divide by n - 1) from exact sums.
double covariance(std::int64_t n, Moments::Wide sij, Moments::Wide si, Moments::Wide sj) {
  const Moments::Wide num = static_cast<Moments::Wide>(n) * sij - si * sj;
  return static_cast<double>(num) / (static_cast<double>(n) * static_cast<double>(n - 1));
}

}  // namespace

PlaneFit fit_plane(const Moments& m, double degenerate_normal_xy) {
  PlaneFit f;
  if (m.n < 2) return f;
  const double n = static_cast<double>(m.n);
  f.gx = static_cast<double>(m.sx) / n;
  f.gy = static_cast<double>(m.sy) / n;
  f.gt_ms = static_cast<double>(m.st) / n / 1000.0;
  Eigen::Matrix3d c;
  c(0, 0) = covariance(m.n, m.sxx, m.sx, m.sx);
  c(0, 1) = c(1, 0) = covariance(m.n, m.sxy, m.sx, m.sy);
  c(1, 1) = covariance(m.n, m.syy, m.sy, m.sy);
  // t is in microseconds in the sums and in milliseconds in the geometry.
  c(0, 2) = c(2, 0) = covariance(m.n, m.sxt, m.sx, m.st) / 1000.0;
  c(1, 2) = c(2, 1) = covariance(m.n, m.syt, m.sy, m.st) / 1000.0;
  c(2, 2) = covariance(m.n, m.stt, m.st, m.st) / 1.0e6;

  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c);
  Eigen::Vector3d v = es.eigenvectors().col(0);  // eigenvalues come sorted ascending
  const double norm = v.norm();
  if (norm > 0) v /= norm;
  if (v(2) < 0 || (v(2) == 0 && (v(0) < 0 || (v(0) == 0 && v(1) < 0)))) v = -v;
  f.lambda_min = es.eigenvalues()(0);
  f.nx = v(0);
  f.ny = v(1);
  f.nt = v(2);
  const double nxy2 = f.nx * f.nx + f.ny * f.ny;
  f.degenerate = !(nxy2 >= degenerate_normal_xy);
  if (f.degenerate) return f;
  const double nxy = std::sqrt(nxy2);
  f.dx = f.ny / nxy;
  f.dy = -f.nx / nxy;
  const double var_d = f.dx * f.dx * c(0, 0) + 2.0 * f.dx * f.dy * c(0, 1) + f.dy * f.dy * c(1, 1);
  f.length = std::sqrt(12.0 * (var_d > 0 ? var_d : 0.0));
  const double speed = -(f.nt / nxy2);
  f.vx = speed * f.nx;
  f.vy = speed * f.ny;
  return f;
}

LineFit2 fit_line2(const Moments& m) {
  LineFit2 f;
  if (m.n < 2) return f;
  const double n = static_cast<double>(m.n);
  f.cx = static_cast<double>(m.sx) / n;
  f.cy = static_cast<double>(m.sy) / n;
  Eigen::Matrix2d c;
  c(0, 0) = covariance(m.n, m.sxx, m.sx, m.sx);
  c(0, 1) = c(1, 0) = covariance(m.n, m.sxy, m.sx, m.sy);
  c(1, 1) = covariance(m.n, m.syy, m.sy, m.sy);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(c);
  f.lambda_max = es.eigenvalues()(1);
  if (!(f.lambda_max > 0)) return f;
  Eigen::Vector2d k = es.eigenvectors().col(0);
  const double norm = k.norm();
  if (norm > 0) k /= norm;
  if (k(0) < 0 || (k(0) == 0 && k(1) < 0)) k = -k;
  f.kx = k(0);
  f.ky = k(1);
  f.dx = f.ky;
  f.dy = -f.kx;
  f.length = std::sqrt(12.0 * f.lambda_max);
  f.valid = true;
  return f;
}

}  // namespace pltrack
