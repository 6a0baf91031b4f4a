#include "shapefit/shape_descriptors.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>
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
  // The hull's vertices and faces in a canonical order (vertices sorted by coordinates, each face
  // starting at its lowest vertex, faces sorted): the hull comes out of CGAL in an order that
  // depends on memory addresses, and the volume's sum would differ in its last digits from run
  // to run.
  using P = std::array<double, 3>;
  std::vector<std::pair<P, int>> verts;
  for (auto v : hull.vertices())
    verts.push_back(
        {{hull.point(v).x(), hull.point(v).y(), hull.point(v).z()}, static_cast<int>(v.idx())});
  std::sort(verts.begin(), verts.end());
  std::vector<int> rank(hull.number_of_vertices() + hull.number_of_removed_vertices(), -1);
  meshio::Mesh h;
  h.V.resize(static_cast<int>(verts.size()), 3);
  for (size_t i = 0; i < verts.size(); ++i) {
    rank[verts[i].second] = static_cast<int>(i);
    h.V.row(static_cast<int>(i)) << verts[i].first[0], verts[i].first[1], verts[i].first[2];
  }
  std::vector<std::array<int, 3>> faces;
  for (auto fc : hull.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(hull.halfedge(fc), hull))
      if (k < 3) t[k++] = rank[v.idx()];
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());  // keeps orientation
    faces.push_back(t);
  }
  std::sort(faces.begin(), faces.end());
  h.F.resize(static_cast<int>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    h.F.row(static_cast<int>(f)) << faces[f][0], faces[f][1], faces[f][2];
  const double vh = meshio::mass_properties(h).volume_m3;
  d.convexity = vh > 0 ? mp.volume_m3 / vh : 1.0;
  d.shape_class = shape_class(d.elongation, d.flatness, t);
  return d;
}

}  // namespace shapefit
