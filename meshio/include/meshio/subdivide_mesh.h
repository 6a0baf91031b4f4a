// Planar 1-to-4 subdivision at the edge midpoints: the same solid with more, smaller faces.
#pragma once
#include "meshio/Mesh.h"

namespace meshio {

// Inputs: mesh (m); levels >= 0. Output: the mesh with every triangle split into 4, `levels`
//   times; no point moves, so volume and mass properties are unchanged.
Mesh subdivide_mesh(const Mesh& mesh, int levels = 1);

}  // namespace meshio
