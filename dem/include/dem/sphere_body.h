// A body made of spheres at one density, with the `uncorrected` (sphere-sum) mass model: exact
// for a lone sphere and for spheres that do not overlap.
#pragma once
#include <vector>

#include "dem/world.h"

namespace dem {

// Inputs: spheres in the body's own frame (m); density_kg_m3 > 0; position of that frame (m).
// Output: a BodySpec at rest.
BodySpec sphere_body(const std::vector<clumplib::Sphere>& spheres, double density_kg_m3,
                     const Eigen::Vector3d& position_m = Eigen::Vector3d::Zero());

}  // namespace dem
