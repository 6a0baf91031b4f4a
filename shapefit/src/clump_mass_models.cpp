#include "shapefit/clump_mass_models.h"

#include "clumplib/sphere_sum_mass.h"
#include "meshio/mass_properties.h"
#include "vdb.h"

namespace shapefit {

namespace detail {

std::array<clumplib::MassModel, 3> clump_mass_models_with_grid(
    const std::vector<clumplib::Sphere>& spheres, const meshio::Mesh& mesh, double rho,
    double union_volume_m3, const openvdb::FloatGrid& ug) {
  std::array<clumplib::MassModel, 3> out;
  out[static_cast<int>(clumplib::MassModelKind::uncorrected)] =
      clumplib::sphere_sum_mass(spheres, rho);

  // Union: integrate the interior voxels, then rescale to the (more accurate) level-set volume.
  const VoxelMoments vm = interior_moments(ug);
  clumplib::MassModel& u = out[static_cast<int>(clumplib::MassModelKind::union_)];
  if (vm.volume_m3 > 0) {
    const Eigen::Vector3d c = vm.first / vm.volume_m3;
    const Eigen::Matrix3d cov = vm.second - vm.volume_m3 * c * c.transpose();
    const double scale = union_volume_m3 / vm.volume_m3;
    u.mass_kg = rho * union_volume_m3;
    u.centre_of_mass_m = c;
    u.inertia_kgm2 = rho * scale * (cov.trace() * Eigen::Matrix3d::Identity() - cov);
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
                                                     double union_volume_m3, double voxel_m) {
  return detail::clump_mass_models_with_grid(spheres, mesh, rho, union_volume_m3,
                                             *detail::union_level_set(spheres, voxel_m));
}

}  // namespace shapefit
