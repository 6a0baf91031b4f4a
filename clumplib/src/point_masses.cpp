#include "clumplib/point_masses.h"

#include <cmath>

namespace clumplib {

std::vector<double> point_masses(const std::vector<Sphere>& spheres, double mass_kg,
                                 const Eigen::Vector3d& com_m,
                                 const Eigen::Matrix3d* principal_axes) {
  const int n = static_cast<int>(spheres.size());
  if (n == 0) throw std::invalid_argument("no spheres");
  double scale = 0;  // length scale, so the features are of order one
  for (const Sphere& s : spheres) scale = std::max(scale, s.centre_m.norm() + s.radius_m);
  const int k = principal_axes ? 6 : 3;
  const Eigen::Matrix3d R = principal_axes ? *principal_axes : Eigen::Matrix3d::Identity();
  Eigen::MatrixXd A(k, n);  // features; the constraint is sum p_i a_i = 0
  Eigen::VectorXd w(n);
  for (int i = 0; i < n; ++i) {
    w[i] = std::pow(spheres[i].radius_m, 3);
    const Eigen::Vector3d d = R.transpose() * (spheres[i].centre_m - com_m) / scale;
    A.block<3, 1>(0, i) = d;
    if (k == 6) A.block<3, 1>(3, i) << d.x() * d.y(), d.x() * d.z(), d.y() * d.z();
  }
  w /= w.sum();
  // Dual of min KL(p || w) s.t. A p = 0, sum p = 1: minimise F(l) = log sum w_i exp(l . a_i);
  // its gradient is the p-weighted mean of a, its Hessian the p-weighted covariance.
  Eigen::VectorXd l = Eigen::VectorXd::Zero(k), p(n), g(k);
  Eigen::MatrixXd H(k, k);
  auto eval = [&](const Eigen::VectorXd& lam) {
    const Eigen::VectorXd z = A.transpose() * lam;
    const double mx = z.maxCoeff();
    for (int i = 0; i < n; ++i) p[i] = w[i] * std::exp(z[i] - mx);
    const double sum = p.sum();
    p /= sum;
    g = A * p;
    H = A * p.asDiagonal() * A.transpose() - g * g.transpose();
    return std::log(sum) + mx;
  };
  double F = eval(l);
  for (int it = 0; it < 500 && g.norm() > 1e-14; ++it) {
    const Eigen::VectorXd step = -(H + 1e-15 * Eigen::MatrixXd::Identity(k, k)).ldlt().solve(g);
    const Eigen::VectorXd g0 = g;
    double t = 1, Ft = F;
    for (int ls = 0; ls < 60; ++ls, t *= 0.5) {
      Ft = eval(l + t * step);
      // Near the optimum F changes by less than its rounding; a falling gradient decides then.
      if (Ft <= F + 1e-4 * t * g0.dot(step) || g.norm() < 0.5 * g0.norm()) break;
    }
    l += t * step;
    F = Ft;
    if (!std::isfinite(F) || l.norm() > 1e8) break;  // diverging: constraints infeasible
  }
  eval(l);
  if (!(g.norm() < 1e-10))
    throw std::invalid_argument(
        principal_axes ? "no positive per-sphere masses give the body's centre of mass and "
                         "principal axes"
                       : "the centre of mass is not inside the hull of the sphere centres, so "
                         "no positive per-sphere masses can match it");
  std::vector<double> m(n);
  for (int i = 0; i < n; ++i) m[i] = mass_kg * p[i];
  return m;
}

}  // namespace clumplib
