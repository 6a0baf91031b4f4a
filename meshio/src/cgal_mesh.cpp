#include "cgal_mesh.h"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>

namespace PMP = CGAL::Polygon_mesh_processing;

namespace meshio::detail {

Soup to_soup(const Mesh& mesh) {
  Soup s;
  s.points.reserve(mesh.V.rows());
  for (int i = 0; i < mesh.V.rows(); ++i)
    s.points.emplace_back(mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));
  s.polygons.reserve(mesh.F.rows());
  for (int f = 0; f < mesh.F.rows(); ++f)
    s.polygons.push_back({static_cast<std::size_t>(mesh.F(f, 0)),
                          static_cast<std::size_t>(mesh.F(f, 1)),
                          static_cast<std::size_t>(mesh.F(f, 2))});
  return s;
}

Mesh from_soup(const Soup& soup) {
  Mesh m;
  m.V.resize(static_cast<int>(soup.points.size()), 3);
  for (size_t i = 0; i < soup.points.size(); ++i)
    m.V.row(i) << soup.points[i].x(), soup.points[i].y(), soup.points[i].z();
  std::vector<Eigen::Vector3i> tris;
  for (const auto& p : soup.polygons)
    for (size_t k = 1; k + 1 < p.size(); ++k)
      tris.emplace_back(static_cast<int>(p[0]), static_cast<int>(p[k]), static_cast<int>(p[k + 1]));
  m.F.resize(static_cast<int>(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) m.F.row(i) = tris[i];
  return m;
}

Mesh from_surface_mesh(const SurfaceMesh& sm) {
  Soup s;
  std::vector<std::size_t> index(sm.number_of_vertices() + sm.number_of_removed_vertices(), 0);
  for (auto v : sm.vertices()) {
    index[v.idx()] = s.points.size();
    s.points.push_back(sm.point(v));
  }
  for (auto f : sm.faces()) {
    std::vector<std::size_t> poly;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) poly.push_back(index[v.idx()]);
    s.polygons.push_back(poly);
  }
  return from_soup(s);
}

bool is_polygon_mesh(const Mesh& mesh) {
  return PMP::is_polygon_soup_a_polygon_mesh(to_soup(mesh).polygons);
}

SurfaceMesh to_surface_mesh(const Mesh& mesh) {
  Soup s = to_soup(mesh);
  SurfaceMesh sm;
  if (!PMP::is_polygon_soup_a_polygon_mesh(s.polygons)) {
    // orient_polygon_soup can loop forever on degenerate polygons (found by fuzzing), so the
    // soup is cleaned first, exactly as CGAL's documentation orders the two calls.
    PMP::repair_polygon_soup(s.points, s.polygons);
    PMP::orient_polygon_soup(s.points, s.polygons);
  }
  PMP::polygon_soup_to_polygon_mesh(s.points, s.polygons, sm);
  return sm;
}

}  // namespace meshio::detail
