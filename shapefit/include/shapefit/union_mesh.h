// The surface of a union of spheres as a closed triangle mesh (OpenVDB level set, then
// volumeToMesh), for pictures, VTK files and tests.
#pragma once
#include <vector>

#include "clumplib/Clump.h"
#include "meshio/Mesh.h"

namespace shapefit {

// Inputs: spheres (m); voxel_m (the surface is within about a voxel of the true one).
// Output: a closed, outward triangle mesh (m).
meshio::Mesh union_mesh(const std::vector<clumplib::Sphere>& spheres, double voxel_m);

}  // namespace shapefit
