// Merge coincident vertices, so that a triangle soup (STL, seams of per-vertex colour) becomes
// an indexed mesh whose topology can be checked.
#pragma once
#include "meshio/Mesh.h"

namespace meshio {

// Inputs: mesh (n x 3 m, m x 3); tolerance_m: vertices closer than this are one vertex
//   (0 = exact coordinate match). Output: a mesh whose vertices are unique and all referenced;
//   faces keep their order and winding.
Mesh weld_vertices(const Mesh& mesh, double tolerance_m = 0.0);

}  // namespace meshio
