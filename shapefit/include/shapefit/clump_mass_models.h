// The three mass models of a clump (see clumplib::MassModelKind).
#pragma once
#include <array>

#include "clumplib/Clump.h"
#include "meshio/Mesh.h"

namespace shapefit {

// Inputs: spheres and mesh in the same frame (m); density_kg_m3; spacing_m of the column grid
//   the union is integrated on (clump_metrics's voxel_size_m is the converged one).
// Output, indexed by MassModelKind: uncorrected (clumplib::sphere_sum_mass); union (mass
//   rho V_union, centre and inertia integrated over the union by column_integrals); mesh (rho
//   times the mesh's exact mass properties).
std::array<clumplib::MassModel, 3> clump_mass_models(const std::vector<clumplib::Sphere>& spheres,
                                                     const meshio::Mesh& mesh, double density_kg_m3,
                                                     double spacing_m);

}  // namespace shapefit
