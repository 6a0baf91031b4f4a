#include "shapefit/column_integrals.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "meshio/mass_properties.h"
#include "meshio/subdivide_mesh.h"
#include "shapefit/union_mesh.h"
#include "support/shapes.h"

namespace {

double ball(double r) { return 4.0 / 3 * M_PI * r * r * r; }

meshio::Mesh rotated(meshio::Mesh m, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  for (int i = 0; i < m.V.rows(); ++i) m.V.row(i) = (R * m.V.row(i).transpose() + t).transpose();
  return m;
}

const meshio::Mesh kNoMesh;

}  // namespace

TEST(ColumnIntegrals, OneBallHasVolumeFourThirdsPiRCubedAndMomentsOfASolidBall) {
  const double r = 0.01;
  const Eigen::Vector3d c(0.003, -0.002, 0.001);
  const auto ci = shapefit::column_integrals({{c, r}}, kNoMesh, r / 200);
  const double V = ball(r);
  EXPECT_NEAR(ci.union_volume_m3 / V, 1.0, 1e-4);
  EXPECT_LT((ci.union_first_m4 / ci.union_volume_m3 - c).norm(), 1e-6 * r);
  // Integral of x x^T over a ball: V (c c^T + r^2 / 5 I).
  const Eigen::Matrix3d S = V * (c * c.transpose() + r * r / 5 * Eigen::Matrix3d::Identity());
  EXPECT_LT((ci.union_second_m5 - S).norm() / S.norm(), 2e-4);
}

TEST(ColumnIntegrals, TwoOverlappingBallsHaveTheLensFormulaVolume) {
  // Equal balls r at distance d overlap in a lens of volume pi (4r + d)(2r - d)^2 / 12.
  const double r = 0.01, d = 0.012;
  const Eigen::Vector3d a(0, 0, 0), b = d * Eigen::Vector3d(1, 2, 2).normalized();
  const auto ci = shapefit::column_integrals({{a, r}, {b, r}}, kNoMesh, r / 200);
  const double lens = M_PI * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  EXPECT_NEAR(ci.union_volume_m3 / (2 * ball(r) - lens), 1.0, 2e-4);
  EXPECT_LT((ci.union_first_m4 / ci.union_volume_m3 - 0.5 * (a + b)).norm(), 1e-5 * r);
}

TEST(ColumnIntegrals, ClosedMeshVolumeByColumnsEqualsItsDivergenceTheoremVolume) {
  // A cube of split faces, turned so no edge is axis-aligned: the columns must neither leak
  // through shared edges nor count a crossing twice.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const meshio::Mesh cube = rotated(meshio::subdivide_mesh(testshapes::box(0.02, 0.01, 0.015), 3),
                                    R, Eigen::Vector3d(0.1, 0.2, -0.05));
  const double exact = meshio::mass_properties(cube).volume_m3;
  for (double h : {0.02 / 64, 0.02 / 256, 0.02 / 1024})
    EXPECT_NEAR(shapefit::column_integrals({}, cube, h).mesh_volume_m3 / exact, 1.0,
                h < 1e-4 ? 2e-4 : 3e-3)
        << "spacing " << h;
  // The same mesh inside out gives the same volume.
  meshio::Mesh flipped = cube;
  flipped.F.col(1).swap(flipped.F.col(2));
  EXPECT_NEAR(shapefit::column_integrals({}, flipped, 0.02 / 256).mesh_volume_m3 / exact, 1.0,
              3e-3);
}

TEST(ColumnIntegrals, MissingAndExcessAreTheRockOutsideAndTheSpheresOutside) {
  const meshio::Mesh rock = testshapes::icosphere(0.01, 5);
  const double Vm = meshio::mass_properties(rock).volume_m3, h = 0.01 / 200;
  // A smaller concentric ball: nothing sticks out, the shell is missing.
  auto in = shapefit::column_integrals({{Eigen::Vector3d::Zero(), 0.008}}, rock, h);
  EXPECT_NEAR(in.excess_m3 / Vm, 0, 1e-4);
  EXPECT_NEAR(in.missing_m3 / (Vm - ball(0.008)), 1.0, 1e-3);
  // A ball far away: all of the rock is missing, all of the ball is excess.
  auto out = shapefit::column_integrals({{Eigen::Vector3d(0.05, 0, 0), 0.005}}, rock, h);
  EXPECT_NEAR(out.missing_m3 / Vm, 1.0, 1e-3);
  EXPECT_NEAR(out.excess_m3 / ball(0.005), 1.0, 1e-3);
  // A ball half in: a cap of the rock is missing; what sticks out is the ball minus the lens.
  const double d = 0.01;  // centre on the rock's surface
  auto half = shapefit::column_integrals({{Eigen::Vector3d(d, 0, 0), 0.004}}, rock, h);
  const double R = 0.01, r = 0.004;
  // Lens of balls R and r at distance d (Weisstein): pi (R + r - d)^2 (d^2 + 2dr - 3r^2 + 2dR +
  // 6rR - 3R^2) / (12 d).
  const double lens = M_PI * std::pow(R + r - d, 2) *
                      (d * d + 2 * d * r - 3 * r * r + 2 * d * R + 6 * r * R - 3 * R * R) /
                      (12 * d);
  EXPECT_NEAR(half.excess_m3 / (ball(r) - lens), 1.0, 0.01);
  EXPECT_NEAR(half.missing_m3 / (Vm - lens), 1.0, 1e-3);
}

TEST(ColumnIntegrals, UnionVolumeAgreesWithTheOpenVdbSurfaceOfTheUnion) {
  // Independent: the union's level-set surface (OpenVDB), its volume by the divergence theorem.
  std::vector<clumplib::Sphere> s = {{Eigen::Vector3d(0, 0, 0), 0.01},
                                     {Eigen::Vector3d(0.012, 0.003, 0), 0.007},
                                     {Eigen::Vector3d(-0.004, 0.009, 0.005), 0.006},
                                     {Eigen::Vector3d(0.02, 0.0, 0.004), 0.003}};
  const double vdb = meshio::mass_properties(shapefit::union_mesh(s, 0.0002)).volume_m3;
  EXPECT_NEAR(shapefit::column_integrals(s, kNoMesh, 0.0001).union_volume_m3 / vdb, 1.0, 3e-3);
}

TEST(ColumnIntegrals, ResultDoesNotDependOnTheNumberOfThreads) {
  const meshio::Mesh rock = testshapes::icosphere(0.01, 4);
  std::vector<clumplib::Sphere> s = {{Eigen::Vector3d(0.002, 0, 0), 0.008},
                                     {Eigen::Vector3d(-0.004, 0.003, 0.001), 0.006}};
  const auto many = shapefit::column_integrals(s, rock, 0.0001);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const auto single = shapefit::column_integrals(s, rock, 0.0001);
  EXPECT_EQ(many.union_volume_m3, single.union_volume_m3);
  EXPECT_EQ(many.missing_m3, single.missing_m3);
  EXPECT_EQ(many.excess_m3, single.excess_m3);
  EXPECT_EQ(many.union_second_m5, single.union_second_m5);
}
