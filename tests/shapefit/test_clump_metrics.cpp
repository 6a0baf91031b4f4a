#include "shapefit/clump_metrics.h"

#include <gtest/gtest.h>

#include "support/shapes.h"

namespace {

// A cube of side 2 cm centred on the origin: eight vertices, all corners.
const meshio::Mesh kCube =
    testshapes::transformed(testshapes::box(0.02, 0.02, 0.02), Eigen::Matrix3d::Identity(),
                            Eigen::Vector3d::Constant(-0.01));

}  // namespace

TEST(ClumpMetrics, TheInscribedSphereOfACubeMissesOneMinusPiOverSixOfItAndExceedsNothing) {
  const double r = 0.01;
  const auto m = shapefit::clump_metrics({{Eigen::Vector3d::Zero(), r}}, kCube);
  EXPECT_NEAR(m.mesh_volume_m3, 8e-6, 1e-18);
  EXPECT_NEAR(m.union_volume_m3 / (4.0 / 3 * M_PI * r * r * r), 1.0, 1e-3);
  EXPECT_NEAR(m.missing_volume_pct, 100 * (1 - M_PI / 6), 0.1);
  EXPECT_NEAR(m.excess_volume_pct, 0.0, 0.05);
  // V_union - V_mesh = excess - missing, whatever the shapes.
  EXPECT_NEAR(m.volume_error_pct, m.excess_volume_pct - m.missing_volume_pct, 1e-9);
  EXPECT_NEAR(m.overlap_ratio, 1.0, 1e-3);  // one sphere: its volume over the measured union
  // Every vertex is a corner, (sqrt 3 - 1) r from the sphere.
  EXPECT_NEAR(m.rms_surface_distance_m, (std::sqrt(3.0) - 1) * r, 1e-12);
  EXPECT_NEAR(m.max_surface_distance_m, (std::sqrt(3.0) - 1) * r, 1e-12);
}

TEST(ClumpMetrics, TheCircumscribedSphereOfACubeMissesNothingAndItsCornersAreOnIt) {
  const double r = 0.01 * std::sqrt(3.0);
  const auto m = shapefit::clump_metrics({{Eigen::Vector3d::Zero(), r}}, kCube);
  const double ball = 4.0 / 3 * M_PI * r * r * r;
  EXPECT_NEAR(m.missing_volume_pct, 0.0, 0.05);
  EXPECT_NEAR(m.excess_volume_pct, 100 * (ball - 8e-6) / 8e-6, 0.2);
  EXPECT_NEAR(m.volume_error_pct, m.excess_volume_pct - m.missing_volume_pct, 1e-9);
  EXPECT_LT(m.max_surface_distance_m, 1e-12);
}

TEST(ClumpMetrics, TwoEqualOverlappingSpheresCountTheirLensOnceInTheUnionAndTwiceInTheSum) {
  // Equal spheres r at distance d share a lens of volume pi (4r + d)(2r - d)^2 / 12; the
  // overlap ratio is the sum of the two over their union.
  const double r = 0.006, d = 0.006;
  const auto m = shapefit::clump_metrics(
      {{Eigen::Vector3d(-d / 2, 0, 0), r}, {Eigen::Vector3d(d / 2, 0, 0), r}}, kCube);
  const double ball = 4.0 / 3 * M_PI * r * r * r,
               lens = M_PI * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  EXPECT_NEAR(m.sphere_volume_sum_m3, 2 * ball, 1e-18);
  EXPECT_NEAR(m.union_volume_m3 / (2 * ball - lens), 1.0, 1e-3);
  EXPECT_NEAR(m.overlap_ratio, 2 * ball / (2 * ball - lens), 2e-3);
  // Both spheres inside the cube (|x| + r = 9 mm < 10 mm): no excess.
  EXPECT_NEAR(m.excess_volume_pct, 0.0, 0.05);
}
