// Distance to a closed mesh, built once per fit and shared by the start and the optimiser: exact
// distances to the nearest triangle and inside tests (a CGAL AABB tree), and, for the
// distance-transform start only, an OpenVDB signed distance grid over the whole interior.
#pragma once
#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "meshio/Mesh.h"

namespace shapefit {

struct InteriorVoxel {
  Eigen::Vector3d centre_m;
  double depth_m;  // distance to the surface, > 0
};

class MeshDistance {
 public:
  // Inputs: closed mesh (m); voxel_m, the spacing of the interior grid (and the fit's length
  //   scale for margins).
  MeshDistance(const meshio::Mesh& mesh, double voxel_m);
  ~MeshDistance();
  MeshDistance(MeshDistance&&) noexcept;
  MeshDistance& operator=(MeshDistance&&) noexcept;

  double voxel_m() const;
  // The mesh's bounding box (m).
  Eigen::Vector3d lower_m() const;
  Eigen::Vector3d upper_m() const;
  // Exact distance (m) from p to the surface, unsigned.
  double surface_distance(const Eigen::Vector3d& p) const;
  // Whether p is inside (majority of three ray-parity tests, so a ray grazing an edge cannot
  // decide it alone).
  bool inside(const Eigen::Vector3d& p) const;
  // Exact signed distance (m, negative inside); gradient, if not null, receives its gradient: the
  // unit vector from the nearest surface point to p, turned outward.
  double signed_distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const;
  // Every voxel centre of an OpenVDB signed distance grid (spacing voxel_m) inside the mesh
  // deeper than 1 % of a voxel, with its depth, in lexicographic order of centres.
  std::vector<InteriorVoxel> interior_voxels() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace shapefit
