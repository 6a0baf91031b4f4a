// Exact mass properties of the solid bounded by a closed, outward-oriented triangle mesh.
#pragma once
#include <Eigen/Core>

#include "meshio/Mesh.h"

namespace meshio {

struct MassProperties {
  double volume_m3 = 0;
  double area_m2 = 0;
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();
  // Inertia tensor about the centroid divided by density (kg m^2 / (kg/m^3) = m^5).
  Eigen::Matrix3d inertia_per_density_m5 = Eigen::Matrix3d::Zero();
  // Eigenvalues of inertia_per_density_m5, ascending, and the matching unit eigenvectors as
  // columns (a right-handed frame). Axis 0 has the smallest moment: the long axis.
  Eigen::Vector3d principal_moments_per_density_m5 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d principal_axes = Eigen::Matrix3d::Identity();
  // Extents along the principal axes, sorted L >= I >= S.
  Eigen::Vector3d principal_dims_m = Eigen::Vector3d::Zero();
  // Diameter of the sphere of the same volume, (6 V / pi)^(1/3).
  double equivalent_diameter_m = 0;
};

// Inputs: mesh (closed, outward, m). Output: the mass properties, computed by summing signed
//   tetrahedra from a reference point near the mesh (divergence theorem; exact for the
//   polyhedron up to rounding), with the canonical tetrahedron covariance (Tonon 2004,
//   J. Math. Stat. 1(1):8-11) for the second moments.
MassProperties mass_properties(const Mesh& mesh);

}  // namespace meshio
