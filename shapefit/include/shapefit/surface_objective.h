// The clump fit's objective (the reference generator's: Coetzee & Nel 2014, sec. 3.2.1): the mean
// squared distance from the mesh vertices to the surface of the sphere union.
#pragma once
#include <vector>

#include "clumplib/Clump.h"
#include "meshio/Mesh.h"

namespace shapefit {

// The spheres that can matter to each vertex, listed once and reused while no sphere has moved
// (centre shift plus radius change) more than a skin since, as a DEM code reuses a Verlet list.
// A sphere left out was more than cutoff + 2 skin above the vertex's nearest, so it is still more
// than the cutoff above: results with the list are the same, bit for bit, as without it.
struct NearSpheres {
  double cutoff_m = -1, skin_m = 0;
  std::vector<clumplib::Sphere> listed_at;  // the spheres when the lists were made
  std::vector<int> first;                   // vertex p's list is index[first[p] .. first[p + 1])
  std::vector<int> index;                   // ascending sphere indices
  int rebuilds = 0;
};

// Inputs: vertices (n x 3, m); spheres; sharpness_per_m k > 0 for the smooth soft-min
//   s(p) = -(1/k) log sum_i exp(-k d_i(p)), d_i(p) = |p - c_i| - r_i (the union's signed distance
//   as k -> inf), or k = 0 for the exact min. gradient: if not null, receives d objective /
//   d (c_x, c_y, c_z, r) per sphere, 4 per sphere in order. near: if not null, the per-vertex
//   sphere lists, made or renewed as needed (same result, less work at large k).
// Output: mean over vertices of s(p)^2 (m^2).
double surface_objective(const meshio::Vertices& vertices,
                         const std::vector<clumplib::Sphere>& spheres, double sharpness_per_m,
                         std::vector<double>* gradient = nullptr, NearSpheres* near = nullptr);

}  // namespace shapefit
