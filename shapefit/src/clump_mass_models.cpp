#include "shapefit/clump_mass_models.h"

#include "clumplib/sphere_sum_mass.h"
#include "meshio/mass_properties.h"
#include "vdb.h"

namespace shapefit {

namespace detail {

std::array<clumplib::MassModel, 3> clump_mass_models_with_columns(
    const std::vector<clumplib::Sphere>& spheres, const meshio::Mesh& mesh, double rho,
    const ColumnIntegrals& c) {
  std::array<clumplib::MassModel, 3> out;
  out[static_cast<int>(clumplib::MassModelKind::uncorrected)] =
      clumplib::sphere_sum_mass(spheres, rho);

  // Union: its volume and moments along the columns; inertia about the centre of mass,
  // I = tr(C) 1 - C with C the covariance integral.
  clumplib::MassModel& u = out[static_cast<int>(clumplib::MassModelKind::union_)];
  if (c.union_volume_m3 > 0) {
    const Eigen::Vector3d com = c.union_first_m4 / c.union_volume_m3;
    const Eigen::Matrix3d cov = c.union_second_m5 - c.union_volume_m3 * com * com.transpose();
    u.mass_kg = rho * c.union_volume_m3;
    u.centre_of_mass_m = com;
    u.inertia_kgm2 = rho * (cov.trace() * Eigen::Matrix3d::Identity() - cov);
  }

  const meshio::MassProperties mp = meshio::mass_properties(mesh);
  clumplib::MassModel& m = out[static_cast<int>(clumplib::MassModelKind::mesh)];
  m.mass_kg = rho * mp.volume_m3;
  m.centre_of_mass_m = mp.centroid_m;
  m.inertia_kgm2 = rho * mp.inertia_per_density_m5;
  return out;
}

}  // namespace detail

std::array<clumplib::MassModel, 3> clump_mass_models(const std::vector<clumplib::Sphere>& spheres,
                                                     const meshio::Mesh& mesh, double rho,
                                                     double spacing_m) {
  return detail::clump_mass_models_with_columns(spheres, mesh, rho,
                                                column_integrals(spheres, mesh, spacing_m));
}

}  // namespace shapefit
