// Signed distance to a closed mesh over its whole bounding box (negative inside), sampled from an
// OpenVDB grid. Built once per fit and shared by the start and the optimiser.
#pragma once
#include <Eigen/Dense>
#include <functional>
#include <memory>

#include "meshio/Mesh.h"

namespace shapefit {

class MeshDistance {
 public:
  // Inputs: closed mesh (m); voxel_m, the grid spacing.
  MeshDistance(const meshio::Mesh& mesh, double voxel_m);
  ~MeshDistance();
  MeshDistance(MeshDistance&&) noexcept;
  MeshDistance& operator=(MeshDistance&&) noexcept;

  double voxel_m() const;
  // Trilinear signed distance (m) and its central-difference gradient at p (m).
  double at(const Eigen::Vector3d& p) const;
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const;
  // Calls f(centre_m, depth_m) for every voxel centre inside the mesh (depth > 0).
  void for_each_interior_voxel(const std::function<void(const Eigen::Vector3d&, double)>& f) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace shapefit
