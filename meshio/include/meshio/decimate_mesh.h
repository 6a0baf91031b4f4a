// Reduce a closed scan to a target face count (CGAL Surface_mesh_simplification edge collapse,
// Lindstrom-Turg placement, which preserves volume).
#pragma once
#include "meshio/Mesh.h"

namespace meshio {

// Inputs: mesh (closed manifold, m); target_faces >= 4. Output: the decimated mesh with at
//   most target_faces faces (unchanged if it already has fewer).
Mesh decimate_mesh(const Mesh& mesh, int target_faces);

}  // namespace meshio
