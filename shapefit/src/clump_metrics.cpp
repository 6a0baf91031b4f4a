#include "shapefit/clump_metrics.h"

#include <cmath>

#include "meshio/mass_properties.h"
#include "vdb.h"

namespace shapefit {

namespace detail {

clumplib::ClumpMetrics clump_metrics_with_grid(const std::vector<clumplib::Sphere>& spheres,
                                               const meshio::Mesh& mesh, double rel_tol,
                                               openvdb::FloatGrid::Ptr* union_grid) {
  clumplib::ClumpMetrics m;
  m.mesh_volume_m3 = meshio::mass_properties(mesh).volume_m3;
  double rmin = INFINITY;
  for (const auto& s : spheres) {
    m.sphere_volume_sum_m3 += 4.0 / 3.0 * M_PI * std::pow(s.radius_m, 3);
    rmin = std::min(rmin, s.radius_m);
  }
  const Eigen::Vector3d lo = mesh.V.colwise().minCoeff().transpose(),
                        hi = mesh.V.colwise().maxCoeff().transpose();
  const double L = (hi - lo).maxCoeff();
  // Refine the voxel from L/40 until the union volume changes by less than rel_tol; spheres too
  // small to show at a coarse voxel show as a change at the next. Stop at L/640 (~10^7 voxels).
  (void)rmin;
  double h = L / 40;
  openvdb::FloatGrid::Ptr U = union_level_set(spheres, h);
  double vu = level_set_volume(*U);
  while (h > L / 640) {
    const double h2 = h / 2;
    auto U2 = union_level_set(spheres, h2);
    const double vu2 = level_set_volume(*U2);
    const bool converged = std::abs(vu2 - vu) <= rel_tol * vu2;
    h = h2;
    U = U2;
    vu = vu2;
    if (converged) break;
  }
  m.voxel_size_m = h;
  m.union_volume_m3 = vu;
  m.overlap_ratio = vu > 0 ? m.sphere_volume_sum_m3 / vu : 0;
  m.volume_error_pct = 100.0 * (vu - m.mesh_volume_m3) / m.mesh_volume_m3;
  const auto M = mesh_level_set(mesh, h);
  m.missing_volume_pct = 100.0 * difference_volume(*M, *U) / m.mesh_volume_m3;
  m.excess_volume_pct = 100.0 * difference_volume(*U, *M) / m.mesh_volume_m3;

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
  if (union_grid) *union_grid = U;
  return m;
}

}  // namespace detail

clumplib::ClumpMetrics clump_metrics(const std::vector<clumplib::Sphere>& spheres,
                                     const meshio::Mesh& mesh, double rel_tol) {
  return detail::clump_metrics_with_grid(spheres, mesh, rel_tol, nullptr);
}

}  // namespace shapefit
