#include "meshio/decimate_mesh.h"

#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include "cgal_mesh.h"
#include "meshio/mesh_error.h"
#include "meshio/weld_vertices.h"

namespace SMS = CGAL::Surface_mesh_simplification;

namespace meshio {

Mesh decimate_mesh(const Mesh& mesh, int target_faces) {
  if (target_faces < 4)
    throw MeshError("decimation target must be at least 4 faces", "use a larger target");
  if (mesh.F.rows() <= target_faces) return mesh;
  detail::SurfaceMesh sm = detail::to_surface_mesh(mesh);
  // A closed triangle mesh has 3F/2 edges; the stop predicate counts edges.
  SMS::Count_stop_predicate<detail::SurfaceMesh> stop(static_cast<std::size_t>(target_faces) * 3 /
                                                      2);
  // Default policies: Lindstrom-Turk cost and placement, which preserve volume to first order
  // (Lindstrom & Turk 1998, "Fast and memory efficient polygonal simplification").
  SMS::edge_collapse(sm, stop);
  sm.collect_garbage();
  return weld_vertices(detail::from_surface_mesh(sm), 0.0);
}

}  // namespace meshio
