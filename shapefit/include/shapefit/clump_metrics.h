// How well a clump represents its rock: volumes by column_integrals, the spacing refined until the
// union volume and the missing + excess volume change by less than rel_tol, and surface distances.
#pragma once
#include "clumplib/Clump.h"
#include "meshio/Mesh.h"

namespace shapefit {

// Inputs: spheres and mesh in the same frame (m); rel_tol of the refinement (1e-3 = 0.1 %).
// Output: mesh volume (exact, polyhedron), union volume, sphere volume sum, overlap ratio, volume
//   error, missing and excess volume (column by column: rock not covered, spheres outside), RMS and
//   max distance from the mesh vertices to the union surface |min_i (|p - c_i| - r_i)| (exact for
//   vertices outside the union, the depth below the nearest sphere surface inside it), and the
//   column spacing used (voxel_size_m).
clumplib::ClumpMetrics clump_metrics(const std::vector<clumplib::Sphere>& spheres,
                                     const meshio::Mesh& mesh, double rel_tol = 1e-3);

}  // namespace shapefit
