// The clump fit's objective (the reference generator's: Coetzee & Nel 2014, sec. 3.2.1): the mean
// squared distance from the mesh vertices to the surface of the sphere union.
#pragma once
#include <vector>

#include "clumplib/Clump.h"
#include "meshio/Mesh.h"

namespace shapefit {

// Inputs: vertices (n x 3, m); spheres; sharpness_per_m k > 0 for the smooth soft-min
//   s(p) = -(1/k) log sum_i exp(-k d_i(p)), d_i(p) = |p - c_i| - r_i (the union's signed distance
//   as k -> inf), or k = 0 for the exact min. gradient: if not null, receives d objective /
//   d (c_x, c_y, c_z, r) per sphere, 4 per sphere in order.
// Output: mean over vertices of s(p)^2 (m^2).
double surface_objective(const meshio::Vertices& vertices,
                         const std::vector<clumplib::Sphere>& spheres, double sharpness_per_m,
                         std::vector<double>* gradient = nullptr);

}  // namespace shapefit
