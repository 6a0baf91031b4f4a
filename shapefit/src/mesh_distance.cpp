#include "shapefit/mesh_distance.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>

#include "vdb.h"

namespace shapefit {
namespace {
using K = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

K::Point_3 point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

struct MeshDistance::Impl {
  meshio::Mesh mesh;
  double voxel_m;
  Triangles triangles;
  Tree tree;
};

MeshDistance::MeshDistance(const meshio::Mesh& mesh, double voxel_m)
    : impl_(std::make_unique<Impl>()) {
  impl_->mesh = mesh;
  impl_->voxel_m = voxel_m;
  auto p = [&](int v) { return K::Point_3(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)); };
  impl_->triangles.reserve(mesh.F.rows());
  for (int f = 0; f < mesh.F.rows(); ++f)
    impl_->triangles.emplace_back(p(mesh.F(f, 0)), p(mesh.F(f, 1)), p(mesh.F(f, 2)));
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  if (!impl_->triangles.empty()) impl_->tree.accelerate_distance_queries();
}
MeshDistance::~MeshDistance() = default;
MeshDistance::MeshDistance(MeshDistance&&) noexcept = default;
MeshDistance& MeshDistance::operator=(MeshDistance&&) noexcept = default;

double MeshDistance::voxel_m() const { return impl_->voxel_m; }
Eigen::Vector3d MeshDistance::lower_m() const {
  return impl_->mesh.V.colwise().minCoeff().transpose();
}
Eigen::Vector3d MeshDistance::upper_m() const {
  return impl_->mesh.V.colwise().maxCoeff().transpose();
}

double MeshDistance::surface_distance(const Eigen::Vector3d& p) const {
  if (impl_->triangles.empty()) return 0.0;
  return std::sqrt(impl_->tree.squared_distance(point(p)));
}

bool MeshDistance::inside(const Eigen::Vector3d& p) const {
  if (impl_->triangles.empty()) return false;
  // Directions with no simple ratios, so no two line up with a mesh's edges by design.
  static const Eigen::Vector3d dirs[3] = {Eigen::Vector3d(0.5773, 0.3119, 0.7547),
                                          Eigen::Vector3d(-0.2887, 0.8651, -0.4103),
                                          Eigen::Vector3d(0.7071, -0.6180, -0.3437)};
  int odd = 0;
  for (const Eigen::Vector3d& d : dirs) {
    const K::Ray_3 ray(point(p), K::Vector_3(d.x(), d.y(), d.z()));
    odd += impl_->tree.number_of_intersected_primitives(ray) % 2;
  }
  return odd >= 2;
}

double MeshDistance::signed_distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  if (impl_->triangles.empty()) {
    if (gradient) gradient->setZero();
    return 0.0;
  }
  const K::Point_3 q = impl_->tree.closest_point(point(p));
  const Eigen::Vector3d away = p - Eigen::Vector3d(q.x(), q.y(), q.z());
  const double d = away.norm();
  const double sign = inside(p) ? -1.0 : 1.0;
  if (gradient) *gradient = d > 0 ? Eigen::Vector3d(sign * away / d) : Eigen::Vector3d::Zero();
  return sign * d;
}

std::vector<InteriorVoxel> MeshDistance::interior_voxels() const {
  // Interior band as deep as the mesh can be (half its smallest extent), so every inside voxel
  // holds its distance.
  const Eigen::Vector3d ext = upper_m() - lower_m();
  const float deep = static_cast<float>(0.5 * ext.minCoeff() / impl_->voxel_m) + 2.0f;
  const auto grid = detail::mesh_level_set(impl_->mesh, impl_->voxel_m, deep, 3.0f);
  std::vector<InteriorVoxel> out;
  // A centre that falls on the surface (a box's face on the grid's planes) gets a distance of
  // either sign in the grid's single precision: only centres deeper than 1 % of a voxel count.
  const float shallowest = static_cast<float>(-0.01 * impl_->voxel_m);
  for (auto it = grid->cbeginValueOn(); it; ++it) {
    if (!it.isVoxelValue() || *it >= shallowest) continue;
    const openvdb::Vec3d w = grid->indexToWorld(it.getCoord());
    out.push_back({Eigen::Vector3d(w.x(), w.y(), w.z()), -static_cast<double>(*it)});
  }
  // Grid iteration order is deterministic, but sort anyway so ties break the same way always.
  std::sort(out.begin(), out.end(), [](const InteriorVoxel& a, const InteriorVoxel& b) {
    return std::lexicographical_compare(a.centre_m.data(), a.centre_m.data() + 3, b.centre_m.data(),
                                        b.centre_m.data() + 3);
  });
  return out;
}

}  // namespace shapefit
