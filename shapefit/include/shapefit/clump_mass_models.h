// The three mass models of a clump (see clumplib::MassModelKind).
#pragma once
#include <array>

#include "clumplib/Clump.h"
#include "meshio/Mesh.h"

namespace shapefit {

// Inputs: spheres and mesh in the same frame (m); density_kg_m3; union_volume_m3 (from
//   clump_metrics) and voxel_m for the union's level set.
// Output, indexed by MassModelKind: uncorrected (clumplib::sphere_sum_mass); union (mass
//   rho V_union, centre and inertia integrated over the union's interior voxels, rescaled to
//   V_union); mesh (rho times the mesh's exact mass properties).
std::array<clumplib::MassModel, 3> clump_mass_models(const std::vector<clumplib::Sphere>& spheres,
                                                     const meshio::Mesh& mesh, double density_kg_m3,
                                                     double union_volume_m3, double voxel_m);

}  // namespace shapefit
