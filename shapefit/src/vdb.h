// Internal: OpenVDB level sets of meshes and sphere unions (not a public header, so callers of
// shapefit need no OpenVDB).
#pragma once
#include <openvdb/openvdb.h>

#include <array>
#include <vector>

#include "clumplib/Clump.h"
#include "meshio/Mesh.h"
#include "shapefit/column_integrals.h"

namespace shapefit::detail {

void init_vdb();

// Narrow-band level set of a closed mesh; interior_band_voxels > 3 fills further inside (use a
// large value for a distance field over the whole interior).
openvdb::FloatGrid::Ptr mesh_level_set(const meshio::Mesh& mesh, double voxel_m,
                                       float interior_band_voxels = 3.0f,
                                       float exterior_band_voxels = 3.0f);

// Narrow-band level set of a union of spheres (ParticlesToLevelSet; no sphere is dropped for being
// small, so the voxel must resolve the smallest sphere for the volume to be accurate).
openvdb::FloatGrid::Ptr union_level_set(const std::vector<clumplib::Sphere>& spheres,
                                        double voxel_m);

// Volume enclosed by a level set (0 for an empty grid).
double level_set_volume(const openvdb::FloatGrid& grid);

// Volume of a minus b, both level sets on the same transform.
double difference_volume(const openvdb::FloatGrid& a, const openvdb::FloatGrid& b);

// Trilinear sample and central-difference gradient of a distance grid at a world point.
double sample(const openvdb::FloatGrid& grid, const Eigen::Vector3d& p);
Eigen::Vector3d sample_gradient(const openvdb::FloatGrid& grid, const Eigen::Vector3d& p);

// Volume, first and second moments of the interior voxels of a level set (about the origin):
// V, integral of x, integral of x x^T.
struct VoxelMoments {
  double volume_m3 = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
};
VoxelMoments interior_moments(const openvdb::FloatGrid& grid);

// clump_metrics, also handing back the column integrals at the final spacing (for the union mass
// model, so they are not integrated twice).
clumplib::ClumpMetrics clump_metrics_with_columns(const std::vector<clumplib::Sphere>& spheres,
                                                  const meshio::Mesh& mesh, double rel_tol,
                                                  ColumnIntegrals* columns);

// clump_mass_models with the union's column integrals given.
std::array<clumplib::MassModel, 3> clump_mass_models_with_columns(
    const std::vector<clumplib::Sphere>& spheres, const meshio::Mesh& mesh, double density_kg_m3,
    const ColumnIntegrals& columns);

}  // namespace shapefit::detail
