#include "shapefit/body_frame.h"

#include <gtest/gtest.h>

#include "meshio/mass_properties.h"
#include "support/shapes.h"

namespace {

const Eigen::Matrix3d kTurn = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
const Eigen::Vector3d kShift(0.12, -0.05, 0.3);

// A 30 x 20 x 10 mm box, turned and moved off the origin.
meshio::Mesh scan() {
  return testshapes::transformed(testshapes::box(0.03, 0.02, 0.01), kTurn, kShift);
}

}  // namespace

TEST(BodyFrame, TheFrameSitsAtTheCentroidWithItsAxesAlongTheBoxEdgesLongestFirst) {
  const shapefit::BodyFrame f = shapefit::body_frame(meshio::mass_properties(scan()));
  EXPECT_LT((f.translation_m - (kTurn * Eigen::Vector3d(0.015, 0.01, 0.005) + kShift)).norm(),
            1e-15);
  EXPECT_NEAR(f.rotation.determinant(), 1.0, 1e-12);  // a rotation, not a reflection
  // Body x, y, z along the box's 30, 20 and 10 mm edges (either sense).
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(std::abs(f.rotation.col(k).dot(kTurn.col(k))), 1.0, 1e-12);
}

TEST(BodyFrame, InTheBodyFrameTheInertiaIsDiagonalAscendingAndTheBoxsClosedForm) {
  // A box a x b x c about its centre: I_xx = V (b^2 + c^2) / 12 and so on (per unit density).
  const double a = 0.03, b = 0.02, c = 0.01, V = a * b * c;
  const meshio::Mesh body =
      shapefit::to_body_frame(scan(), shapefit::body_frame(meshio::mass_properties(scan())));
  const meshio::MassProperties p = meshio::mass_properties(body);
  EXPECT_LT(p.centroid_m.norm(), 1e-15);
  const Eigen::Vector3d want(V * (b * b + c * c) / 12, V * (a * a + c * c) / 12,
                             V * (a * a + b * b) / 12);
  const Eigen::Matrix3d& I = p.inertia_per_density_m5;
  EXPECT_LT((I.diagonal() - want).norm(), 1e-9 * want.norm());
  EXPECT_LT((I - Eigen::Matrix3d(I.diagonal().asDiagonal())).norm(), 1e-9 * want.norm());
  // The box's extents along the body axes are its edges, longest along x.
  const Eigen::Vector3d extent = body.V.colwise().maxCoeff() - body.V.colwise().minCoeff();
  EXPECT_LT((extent - Eigen::Vector3d(a, b, c)).norm(), 1e-14);
}
