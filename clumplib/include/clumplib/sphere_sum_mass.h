// The `uncorrected` mass model: each sphere a solid ball of the given density, summed.
#pragma once
#include <vector>

#include "clumplib/Clump.h"

namespace clumplib {

// Inputs: spheres (m); density_kg_m3. Output: mass sum rho 4/3 pi r^3, the mass-weighted centre,
//   and the inertia about it: each ball 2/5 m r^2 I plus the parallel-axis term
//   m (|d|^2 I - d d^T) (Steiner). Overlapping volume is counted once per sphere.
MassModel sphere_sum_mass(const std::vector<Sphere>& spheres, double density_kg_m3);

}  // namespace clumplib
