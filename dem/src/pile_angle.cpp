#include "dem/pile_angle.h"

#include <algorithm>
#include <cmath>

namespace dem {

PileAngles pile_angle(const World& w, double L, int n) {
  const double h = L / n;
  // The upper envelope: each sphere above the platform raises the cells under it to its cap.
  std::vector<double> top(static_cast<size_t>(n) * n, -INFINITY);
  for (size_t k = 0; k < w.sphere_count(); ++k) {
    if (!w.body_active(w.sphere_body(k))) continue;
    const Eigen::Vector3d p = w.sphere_position(k);
    const double r = w.sphere_radius(k);
    if (p.z() < 0) continue;  // fallen off the platform
    const int i0 = std::max(0, static_cast<int>(std::floor((p.x() - r) / h)));
    const int i1 = std::min(n - 1, static_cast<int>(std::floor((p.x() + r) / h)));
    const int j0 = std::max(0, static_cast<int>(std::floor((p.y() - r) / h)));
    const int j1 = std::min(n - 1, static_cast<int>(std::floor((p.y() + r) / h)));
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) {
        const double dx = (i + 0.5) * h - p.x(), dy = (j + 0.5) * h - p.y();
        const double rho2 = dx * dx + dy * dy;
        if (rho2 < r * r) {
          double& t = top[static_cast<size_t>(i) * n + j];
          t = std::max(t, p.z() + std::sqrt(r * r - rho2));
        }
      }
  }
  PileAngles out;
  out.profiles.resize(8);
  const double a = L / 2;
  for (int side = 0; side < 4; ++side)
    for (int half = 0; half < 2; ++half) {
      // Least squares for the plane z = c + g_d d + g_t t through the half-flank's surface.
      Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
      Eigen::Vector3d Atz = Eigen::Vector3d::Zero();
      int cells = 0;
      auto& prof = out.profiles[2 * side + half];
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const double cx = (i + 0.5) * h - a, cy = (j + 0.5) * h - a;
          // d: towards the side along its normal; t: along the side.
          const double d = side == 0 ? -cx : side == 1 ? cx : side == 2 ? -cy : cy;
          const double t = side < 2 ? cy : cx;
          if (d < std::abs(t) || (t < 0) != (half == 0)) continue;  // not this half-flank
          const double z = top[static_cast<size_t>(i) * n + j];
          if (!std::isfinite(z) || d < 0.2 * a || d > 0.9 * a) continue;
          const Eigen::Vector3d row(1, d, t);
          AtA += row * row.transpose(), Atz += row * z, ++cells;
          prof.push_back({d, z});
        }
      // A plane needs cells spread along and across the flank: a handful is not a surface.
      Eigen::LDLT<Eigen::Matrix3d> ldlt(AtA);
      if (cells < 6 || ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-9)) {
        prof.clear();
        continue;
      }
      const Eigen::Vector3d c = ldlt.solve(Atz);
      // The steepest slope of the plane, if it falls towards the side; a flank rising towards
      // its edge holds no pile to speak of, and reads 0.
      const double g = std::hypot(c[1], c[2]);
      out.angles_deg.push_back(c[1] < 0 ? std::atan(g) * 180 / M_PI : 0.0);
    }
  return out;
}

}  // namespace dem
