#include "shapefit/clump_metrics.h"

#include <cmath>

#include "meshio/mass_properties.h"
#include "shapefit/column_integrals.h"
#include "vdb.h"

namespace shapefit {

namespace detail {

clumplib::ClumpMetrics clump_metrics_with_columns(const std::vector<clumplib::Sphere>& spheres,
                                                  const meshio::Mesh& mesh, double rel_tol,
                                                  ColumnIntegrals* columns) {
  clumplib::ClumpMetrics m;
  m.mesh_volume_m3 = meshio::mass_properties(mesh).volume_m3;
  for (const auto& s : spheres)
    m.sphere_volume_sum_m3 += 4.0 / 3.0 * M_PI * std::pow(s.radius_m, 3);
  const Eigen::Vector3d lo = mesh.V.colwise().minCoeff().transpose(),
                        hi = mesh.V.colwise().maxCoeff().transpose();
  const double L = (hi - lo).maxCoeff();
  // Halve the column spacing from L/64 until the union volume and the missing + excess volume
  // each change by less than rel_tol (of the union's and of the mesh's volume); spheres too
  // small to show at a coarse spacing show as a change at the next. Stop at L/2048.
  double h = L / 64;
  ColumnIntegrals c = column_integrals(spheres, mesh, h);
  while (h > L / 2048) {
    const ColumnIntegrals c2 = column_integrals(spheres, mesh, h / 2);
    const bool converged =
        std::abs(c2.union_volume_m3 - c.union_volume_m3) <= rel_tol * c2.union_volume_m3 &&
        std::abs(c2.missing_m3 + c2.excess_m3 - c.missing_m3 - c.excess_m3) <=
            rel_tol * m.mesh_volume_m3;
    h /= 2;
    c = c2;
    if (converged) break;
  }
  m.voxel_size_m = h;
  m.union_volume_m3 = c.union_volume_m3;
  m.overlap_ratio = c.union_volume_m3 > 0 ? m.sphere_volume_sum_m3 / c.union_volume_m3 : 0;
  m.volume_error_pct = 100.0 * (c.union_volume_m3 - m.mesh_volume_m3) / m.mesh_volume_m3;
  m.missing_volume_pct = 100.0 * c.missing_m3 / m.mesh_volume_m3;
  m.excess_volume_pct = 100.0 * c.excess_m3 / m.mesh_volume_m3;

  double sum2 = 0, dmax = 0;
  for (int p = 0; p < mesh.V.rows(); ++p) {
    double d = INFINITY;
    for (const auto& s : spheres)
      d = std::min(d, (mesh.V.row(p).transpose() - s.centre_m).norm() - s.radius_m);
    sum2 += d * d;
    dmax = std::max(dmax, std::abs(d));
  }
  m.rms_surface_distance_m =
      std::sqrt(sum2 / std::max<double>(1.0, static_cast<double>(mesh.V.rows())));
  m.max_surface_distance_m = dmax;
  if (columns) *columns = c;
  return m;
}

}  // namespace detail

clumplib::ClumpMetrics clump_metrics(const std::vector<clumplib::Sphere>& spheres,
                                     const meshio::Mesh& mesh, double rel_tol) {
  return detail::clump_metrics_with_columns(spheres, mesh, rel_tol, nullptr);
}

}  // namespace shapefit
