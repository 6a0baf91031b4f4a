#include "shapefit/mesh_distance.h"

#include "vdb.h"

namespace shapefit {

struct MeshDistance::Impl {
  openvdb::FloatGrid::Ptr grid;
};

MeshDistance::MeshDistance(const meshio::Mesh& mesh, double voxel_m)
    : impl_(std::make_unique<Impl>()) {
  // Interior band as deep as the mesh can be (half its smallest extent), so every inside voxel
  // holds its distance; outside, a band of 8 voxels carries the gradient that pulls a straying
  // centre back (beyond it the distance is clamped and the optimiser's bounds take over).
  const Eigen::Vector3d ext = mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff();
  const float inside = static_cast<float>(0.5 * ext.minCoeff() / voxel_m) + 2.0f;
  impl_->grid = detail::mesh_level_set(mesh, voxel_m, inside, 8.0f);
}
MeshDistance::~MeshDistance() = default;
MeshDistance::MeshDistance(MeshDistance&&) noexcept = default;
MeshDistance& MeshDistance::operator=(MeshDistance&&) noexcept = default;

double MeshDistance::voxel_m() const { return impl_->grid->voxelSize()[0]; }
double MeshDistance::at(const Eigen::Vector3d& p) const { return detail::sample(*impl_->grid, p); }
Eigen::Vector3d MeshDistance::gradient(const Eigen::Vector3d& p) const {
  return detail::sample_gradient(*impl_->grid, p);
}

void MeshDistance::for_each_interior_voxel(
    const std::function<void(const Eigen::Vector3d&, double)>& f) const {
  const openvdb::FloatGrid& g = *impl_->grid;
  for (auto it = g.cbeginValueOn(); it; ++it) {
    if (!it.isVoxelValue() || *it >= 0) continue;
    const openvdb::Vec3d w = g.indexToWorld(it.getCoord());
    f(Eigen::Vector3d(w.x(), w.y(), w.z()), -static_cast<double>(*it));
  }
}

}  // namespace shapefit
