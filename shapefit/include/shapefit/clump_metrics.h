// How well a clump represents its rock: volumes on OpenVDB level sets, refined until the union
// volume changes by less than rel_tol, and surface distances.
#pragma once
#include "clumplib/Clump.h"
#include "meshio/Mesh.h"

namespace shapefit {

// Inputs: spheres and mesh in the same frame (m); rel_tol of the voxel refinement (1e-3 = 0.1 %).
// Output: mesh volume (exact, polyhedron), union volume (level set), sphere volume sum, overlap
//   ratio, volume error, missing and excess volume (level-set CSG differences), RMS and max
//   distance from the mesh vertices to the union surface |min_i (|p - c_i| - r_i)| (exact for
//   vertices outside the union, the depth below the nearest sphere surface inside it), and the
//   voxel size used.
clumplib::ClumpMetrics clump_metrics(const std::vector<clumplib::Sphere>& spheres,
                                     const meshio::Mesh& mesh, double rel_tol = 1e-3);

}  // namespace shapefit
