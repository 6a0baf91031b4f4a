// A clump as the DEM codes take it: spheres about the chosen mass model's centre of mass, with
// that model's mass and inertia. Exports and the solver both start from this.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "clumplib/Clump.h"

namespace clumplib {

struct CentredBody {
  std::vector<Sphere> spheres;  // centres relative to the centre of mass, body axes, m
  double mass_kg = 0;
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  // about the centre of mass, body axes
  Eigen::Vector3d principal_moments_kgm2 = Eigen::Vector3d::Zero();  // ascending
  Eigen::Matrix3d principal_axes = Eigen::Matrix3d::Identity();      // columns, right-handed
};

// Inputs: clump (body frame), mass model. Output: the spheres shifted so the model's centre of
// mass is the origin (axes unchanged), its mass and inertia tensor, and that tensor's
// eigen-decomposition.
CentredBody centred_body(const Clump& clump, MassModelKind kind);

}  // namespace clumplib
