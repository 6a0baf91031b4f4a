#include "meshio/make_rock.h"

#include <CGAL/convex_hull_3.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include "cgal_mesh.h"
#include "meshio/mass_properties.h"
#include "meshio/mesh_error.h"
#include "meshio/splitmix64.h"
#include "meshio/subdivide_mesh.h"

namespace meshio {
namespace {

// CGAL's hull comes out in an order that depends on its internal random state; sorting the
// vertices and faces makes the rock a function of the seed alone.
Mesh canonical_order(const Mesh& m) {
  std::vector<int> order(m.V.rows());
  std::iota(order.begin(), order.end(), 0);
  auto row = [&](int i) { return std::array<double, 3>{m.V(i, 0), m.V(i, 1), m.V(i, 2)}; };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return row(a) < row(b); });
  std::vector<int> inverse(order.size());
  Mesh o;
  o.V.resize(m.V.rows(), 3);
  for (size_t k = 0; k < order.size(); ++k) {
    inverse[order[k]] = static_cast<int>(k);
    o.V.row(k) = m.V.row(order[k]);
  }
  std::vector<std::array<int, 3>> faces;
  for (int f = 0; f < m.F.rows(); ++f) {
    std::array<int, 3> t{inverse[m.F(f, 0)], inverse[m.F(f, 1)], inverse[m.F(f, 2)]};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());  // keeps the winding
    faces.push_back(t);
  }
  std::sort(faces.begin(), faces.end());
  o.F.resize(m.F.rows(), 3);
  for (size_t f = 0; f < faces.size(); ++f) o.F.row(f) << faces[f][0], faces[f][1], faces[f][2];
  return o;
}

}  // namespace

Mesh make_rock(const RockShape& shape, uint64_t seed) {
  if (!(shape.elongation > 0 && shape.elongation <= 1 && shape.flatness > 0 && shape.flatness <= 1))
    throw MeshError("rock axis ratios must be in (0, 1]", "elongation = I/L, flatness = S/I");
  if (!(shape.equivalent_diameter_m > 0) || shape.hull_points < 8 || shape.subdivisions < 0 ||
      shape.subdivisions > 6)
    throw MeshError("rock needs a positive size and at least 8 hull points", "check the shape");
  SplitMix64 rng{seed};
  const Eigen::Vector3d axes(1.0, shape.elongation, shape.elongation * shape.flatness);
  // Random orientation from a random unit quaternion.
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  const Eigen::Matrix3d R = q.toRotationMatrix();
  std::vector<detail::Point> pts;
  for (int i = 0; i < shape.hull_points; ++i) {
    Eigen::Vector3d d(rng.normal(), rng.normal(), rng.normal());
    d.normalize();
    const double pull = 1.0 - shape.jitter * rng.uniform();
    const Eigen::Vector3d p = R * (pull * d.cwiseProduct(axes));
    pts.emplace_back(p.x(), p.y(), p.z());
  }
  detail::SurfaceMesh hull;
  CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
  Mesh m = canonical_order(detail::from_surface_mesh(hull));
  m = subdivide_mesh(m, shape.subdivisions);
  const MassProperties mp = mass_properties(m);
  const double scale = shape.equivalent_diameter_m / mp.equivalent_diameter_m;
  for (int i = 0; i < m.V.rows(); ++i)
    m.V.row(i) = (m.V.row(i) - mp.centroid_m.transpose()) * scale;
  return m;
}

}  // namespace meshio
