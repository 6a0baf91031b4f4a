// Topological and geometric checks of a triangle mesh.
#pragma once
#include "meshio/Mesh.h"

namespace meshio {

// Inputs: mesh (welded). check_self_intersections: run CGAL's box-intersection test
//   (O(m log m), the costly part).
// Output: counts of boundary edges, non-manifold edges and vertices, misoriented edges,
//   degenerate faces, edge-connected components, self-intersecting face pairs and the signed
//   volume (m^3).
MeshChecks check_mesh(const Mesh& mesh, bool check_self_intersections = true);

// Inputs: checks from check_mesh. Throws MeshError naming the first problem that makes the mesh
//   unusable as a solid (non-manifold, open, several components, misoriented, degenerate faces,
//   flat, inside-out), with a hint; returns normally when the mesh is a closed solid.
//   Self-intersections are not refused: the divergence-theorem volume of a closed oriented
//   surface is still its winding-number volume, and scans often have a few tiny folds. Callers
//   warn about them (see MeshChecks::self_intersecting_pairs).
void require_solid(const MeshChecks& checks);

}  // namespace meshio
