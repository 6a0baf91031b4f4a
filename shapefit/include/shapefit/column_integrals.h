// Volumes and moments of a union of spheres, and of its overlap with a closed mesh, integrated
// along parallel columns: exact along each column (a sphere's chord and a triangle's crossing are
// solved in closed form), the midpoint rule across columns. Watertight: a column through a shared
// edge or vertex is given to exactly one triangle (half-open scanline rule on canonically ordered
// edges), so no column leaks in or out of the mesh.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "clumplib/Clump.h"
#include "meshio/Mesh.h"

namespace shapefit {

struct ColumnIntegrals {
  double spacing_m = 0;                                       // of the column grid
  double union_volume_m3 = 0;                                 // V(U), U the union of the spheres
  double mesh_volume_m3 = 0;                                  // V(M) by the same columns
  double missing_m3 = 0;                                      // V(M - U): rock not covered
  double excess_m3 = 0;                                       // V(U - M): spheres outside the rock
  Eigen::Vector3d union_first_m4 = Eigen::Vector3d::Zero();   // integral over U of x
  Eigen::Matrix3d union_second_m5 = Eigen::Matrix3d::Zero();  // integral over U of x x^T
};

// Inputs: spheres (m); a closed, consistently oriented triangle mesh (m) in the same frame (may be
//   empty: then only the union's integrals); spacing_m, the column grid's spacing (> 0).
// Output: the integrals above. The columns run along the longest extent, so there are fewest of
//   them; the result is the same for any thread count (rows are summed in order).
ColumnIntegrals column_integrals(const std::vector<clumplib::Sphere>& spheres,
                                 const meshio::Mesh& mesh, double spacing_m);

}  // namespace shapefit
