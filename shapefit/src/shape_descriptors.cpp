#include "shapefit/shape_descriptors.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <cmath>
#include <vector>

#include "meshio/mass_properties.h"

namespace shapefit {

ShapeDescriptors shape_descriptors(const meshio::Mesh& mesh, const meshio::MassProperties& mp,
                                   const ClassThresholds& t) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  ShapeDescriptors d;
  const Eigen::Vector3d dims = mp.principal_dims_m;  // L >= I >= S
  d.elongation = dims[0] > 0 ? dims[1] / dims[0] : 1.0;
  d.flatness = dims[1] > 0 ? dims[2] / dims[1] : 1.0;
  d.sphericity =
      mp.area_m2 > 0 ? std::cbrt(M_PI) * std::pow(6.0 * mp.volume_m3, 2.0 / 3.0) / mp.area_m2 : 0.0;
  std::vector<K::Point_3> pts;
  pts.reserve(mesh.V.rows());
  for (int i = 0; i < mesh.V.rows(); ++i)
    pts.emplace_back(mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));
  CGAL::Surface_mesh<K::Point_3> hull;
  CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
  meshio::Mesh h;
  h.V.resize(static_cast<int>(hull.number_of_vertices()), 3);
  int i = 0;
  for (auto v : hull.vertices()) {
    h.V.row(i++) << hull.point(v).x(), hull.point(v).y(), hull.point(v).z();
  }
  h.F.resize(static_cast<int>(hull.number_of_faces()), 3);
  int f = 0;
  for (auto fc : hull.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(hull.halfedge(fc), hull))
      h.F(f, k++) = static_cast<int>(v.idx());
    ++f;
  }
  const double vh = meshio::mass_properties(h).volume_m3;
  d.convexity = vh > 0 ? mp.volume_m3 / vh : 1.0;
  d.shape_class = shape_class(d.elongation, d.flatness, t);
  return d;
}

}  // namespace shapefit
