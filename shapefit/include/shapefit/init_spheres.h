// Starting spheres for the clump fit.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "clumplib/Clump.h"
#include "meshio/Mesh.h"
#include "shapefit/mesh_distance.h"

namespace shapefit {

enum class InitMethod {
  random,   // the reference generator's: seeded random centres inside the mesh, each sphere the
            // largest one there (touching the surface)
  distance  // distance transform (as the CLUMP code): the largest inscribed sphere, carve a
            // ball of carve_fraction of its radius out of the distance field, repeat
};
InitMethod parse_init_method(const std::string& name);  // throws std::invalid_argument
std::string init_method_name(InitMethod m);

struct InitOptions {
  InitMethod method = InitMethod::random;
  uint64_t seed = 1;
  double carve_fraction = 0.6;  // distance method: overlap allowed between successive spheres
};

// Inputs: the mesh's distance field; n spheres >= 1; options. Output: n spheres with centres
//   inside the mesh, deterministic for a seed.
std::vector<clumplib::Sphere> init_spheres(const MeshDistance& distance, int n,
                                           const InitOptions& options = {});

}  // namespace shapefit
