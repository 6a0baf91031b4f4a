#include "meshio/repair_mesh.h"

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <algorithm>
#include <sstream>

#include "cgal_mesh.h"
#include "meshio/check_mesh.h"
#include "meshio/weld_vertices.h"

namespace PMP = CGAL::Polygon_mesh_processing;

namespace meshio {

Mesh repair_mesh(const Mesh& mesh, std::vector<std::string>& changes,
                 const RepairOptions& options) {
  auto say = [&](auto... parts) {
    std::ostringstream s;
    (s << ... << parts);
    changes.push_back(s.str());
  };
  const MeshChecks before = check_mesh(mesh, false);
  detail::Soup soup = detail::to_soup(mesh);
  const size_t p0 = soup.points.size(), f0 = soup.polygons.size();
  PMP::repair_polygon_soup(soup.points, soup.polygons);
  if (soup.polygons.size() != f0)
    say("dropped ", f0 - soup.polygons.size(), " degenerate or duplicate faces");
  if (soup.points.size() < p0)
    say("merged or dropped ", p0 - soup.points.size(), " duplicate or unused vertices");

  const size_t p1 = soup.points.size();
  PMP::orient_polygon_soup(soup.points, soup.polygons);
  if (soup.points.size() > p1) say("split ", soup.points.size() - p1, " non-manifold vertices");
  detail::SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(soup.points, soup.polygons, sm);

  const std::size_t stitched = PMP::stitch_borders(sm);
  if (stitched > 0) say("stitched ", stitched, " border edge pairs");

  // Fill holes no longer than max_hole_edges; a longer border is damage we do not invent.
  std::vector<detail::SurfaceMesh::Halfedge_index> borders;
  PMP::extract_boundary_cycles(sm, std::back_inserter(borders));
  int filled = 0, left_open = 0;
  for (auto h : borders) {
    int len = 0;
    for (auto hh : CGAL::halfedges_around_face(h, sm)) {
      (void)hh;
      ++len;
    }
    if (len <= options.max_hole_edges) {
      std::vector<detail::SurfaceMesh::Face_index> patch;
      PMP::triangulate_hole(sm, h, std::back_inserter(patch));
      ++filled;
    } else {
      ++left_open;
    }
  }
  if (filled > 0) say("filled ", filled, " holes");
  if (left_open > 0)
    say("left ", left_open, " holes longer than ", options.max_hole_edges, " edges open");

  const auto nf_before = sm.number_of_faces();
  PMP::remove_degenerate_faces(sm);
  sm.collect_garbage();
  if (sm.number_of_faces() < nf_before)
    say("dropped ", nf_before - sm.number_of_faces(), " degenerate faces");

  // "Largest" by surface area: CGAL's default counts faces, which keeps a finely meshed chip
  // over a coarsely meshed rock.
  auto area = sm.add_property_map<detail::SurfaceMesh::Face_index, double>("f:area", 0.0).first;
  for (auto f : sm.faces()) area[f] = PMP::face_area(f, sm);
  const std::size_t removed =
      PMP::keep_largest_connected_components(sm, 1, CGAL::parameters::face_size_map(area));
  sm.remove_property_map(area);
  if (removed > 0) {
    sm.collect_garbage();
    say("kept the largest component, dropped ", removed, " others");
  }
  if (CGAL::is_closed(sm) && !PMP::is_outward_oriented(sm)) {
    PMP::reverse_face_orientations(sm);
    say("reversed the orientation so faces point outward");
  }
  Mesh out = weld_vertices(detail::from_surface_mesh(sm), 0.0);
  const MeshChecks after = check_mesh(out, false);
  // orient_polygon_soup flips faces without reporting it: say so from the edge counts.
  if (before.misoriented_edges > 0 && after.misoriented_edges == 0)
    say("made ", before.misoriented_edges, " misoriented edges consistent");
  return out;
}

}  // namespace meshio
