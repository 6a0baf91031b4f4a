// CGAL's optimal oriented bounding box (Chang, Gorissen & Melchior 2011), as a second view of
// the particle's dimensions beside the inertia-axis extents.
#pragma once
#include <Eigen/Core>

#include "meshio/Mesh.h"

namespace meshio {

struct OrientedBox {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // unit axes as columns, longest first
  Eigen::Vector3d dims_m = Eigen::Vector3d::Zero();    // edge lengths, descending
};

// Inputs: mesh (m). Output: the minimum-volume oriented box (CGAL::oriented_bounding_box).
OrientedBox oriented_bounding_box(const Mesh& mesh);

}  // namespace meshio
