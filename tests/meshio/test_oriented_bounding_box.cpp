#include "meshio/oriented_bounding_box.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "support/shapes.h"

TEST(OrientedBoundingBox, RotatedBoxIsRecoveredWithItsEdgeLengths) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const meshio::Mesh m =
      testshapes::transformed(testshapes::box(0.3, 0.2, 0.1), R, Eigen::Vector3d(1, 2, 3));
  const meshio::OrientedBox b = meshio::oriented_bounding_box(m);
  EXPECT_NEAR(b.dims_m[0], 0.3, 1e-6);
  EXPECT_NEAR(b.dims_m[1], 0.2, 1e-6);
  EXPECT_NEAR(b.dims_m[2], 0.1, 1e-6);
  EXPECT_NEAR(std::abs(b.axes.col(0).dot(R.col(0))), 1.0, 1e-6);
  EXPECT_TRUE(
      (b.centre_m - (R * Eigen::Vector3d(0.15, 0.1, 0.05) + Eigen::Vector3d(1, 2, 3))).norm() <
      1e-6);
}
