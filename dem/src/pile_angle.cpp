#include "dem/pile_angle.h"

#include <algorithm>
#include <array>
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
  // Least squares for the plane z = c + g_d d + g_t t through each half-flank's surface, in one
  // pass over the cells (a cell on a diagonal belongs to both flanks that meet there).
  std::array<Eigen::Matrix3d, 8> AtA;
  std::array<Eigen::Vector3d, 8> Atz;
  std::array<int, 8> cells{};
  AtA.fill(Eigen::Matrix3d::Zero());
  Atz.fill(Eigen::Vector3d::Zero());
  const double a = L / 2;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double z = top[static_cast<size_t>(i) * n + j];
      if (!std::isfinite(z)) continue;
      const double cx = (i + 0.5) * h - a, cy = (j + 0.5) * h - a;
      for (int side = 0; side < 4; ++side) {
        // d: towards the side along its normal; t: along the side.
        const double d = side == 0 ? -cx : side == 1 ? cx : side == 2 ? -cy : cy;
        const double t = side < 2 ? cy : cx;
        if (d < std::abs(t) || d < 0.2 * a || d > 0.9 * a) continue;  // not this flank's fit
        const int f = 2 * side + (t < 0 ? 0 : 1);
        const Eigen::Vector3d row(1, d, t);
        AtA[f] += row * row.transpose(), Atz[f] += row * z, ++cells[f];
        out.profiles[f].push_back({d, z});
      }
    }
  for (int f = 0; f < 8; ++f) {
    // A plane needs cells spread along and across the flank: a handful is not a surface.
    Eigen::LDLT<Eigen::Matrix3d> ldlt(AtA[f]);
    if (cells[f] < 6 || ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-9)) {
      out.profiles[f].clear();
      continue;
    }
    const Eigen::Vector3d c = ldlt.solve(Atz[f]);
    // The steepest slope of the plane, if it falls towards the side; a flank rising towards its
    // edge holds no pile to speak of, and reads 0.
    const double g = std::hypot(c[1], c[2]);
    out.angles_deg.push_back(c[1] < 0 ? std::atan(g) * 180 / M_PI : 0.0);
  }
  return out;
}

}  // namespace dem
