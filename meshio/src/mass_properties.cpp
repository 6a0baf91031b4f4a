#include "meshio/mass_properties.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>

namespace meshio {

MassProperties mass_properties(const Mesh& mesh) {
  MassProperties mp;
  if (mesh.F.rows() == 0) return mp;
  // Sum over signed tetrahedra (r, a, b, c). Taking r at the vertex mean keeps the terms small
  // so that translation far from the origin does not cost digits.
  const Eigen::Vector3d r = mesh.V.colwise().mean().transpose();
  double vol = 0, area = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of x x^T dV about r
  for (int f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)).transpose() - r;
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1)).transpose() - r;
    const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2)).transpose() - r;
    const double det = a.dot(b.cross(c));  // 6 x signed volume of the tetrahedron
    const Eigen::Vector3d s = a + b + c;
    vol += det / 6.0;
    first += det / 24.0 * s;
    // Canonical tetrahedron covariance (Tonon 2004): integral of x x^T over (0, a, b, c)
    // = det / 120 * (a a^T + b b^T + c c^T + s s^T).
    second += det / 120.0 *
              (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  mp.volume_m3 = vol;
  mp.area_m2 = area;
  if (!(vol > 0)) return mp;
  const Eigen::Vector3d m1 = first / vol;
  mp.centroid_m = r + m1;
  const Eigen::Matrix3d cov = second - vol * m1 * m1.transpose();  // about the centroid
  Eigen::Matrix3d J = cov.trace() * Eigen::Matrix3d::Identity() - cov;
  J = 0.5 * (J + J.transpose());
  mp.inertia_per_density_m5 = J;

  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(J);
  mp.principal_moments_per_density_m5 = es.eigenvalues();
  Eigen::Matrix3d axes = es.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) *= -1.0;  // right-handed
  mp.principal_axes = axes;

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (int i = 0; i < mesh.V.rows(); ++i) {
    const Eigen::Vector3d p = axes.transpose() * (mesh.V.row(i).transpose() - mp.centroid_m);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Eigen::Vector3d dims = hi - lo;
  std::sort(dims.data(), dims.data() + 3, std::greater<double>());
  mp.principal_dims_m = dims;
  mp.equivalent_diameter_m = std::cbrt(6.0 * vol / M_PI);
  return mp;
}

}  // namespace meshio
