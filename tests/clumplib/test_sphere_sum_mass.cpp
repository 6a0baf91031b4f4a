#include "clumplib/sphere_sum_mass.h"

#include <gtest/gtest.h>

TEST(SphereSumMass, SolidBallHasTwoFifthsMRSquared) {
  const auto m = clumplib::sphere_sum_mass({{Eigen::Vector3d(1, 2, 3), 0.5}}, 1000);
  const double mass = 1000 * 4.0 / 3 * M_PI * 0.125;
  EXPECT_NEAR(m.mass_kg, mass, 1e-9);
  EXPECT_TRUE(m.centre_of_mass_m.isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(m.inertia_kgm2.isApprox(Eigen::Matrix3d::Identity() * 0.4 * mass * 0.25, 1e-12));
}

TEST(SphereSumMass, UnequalBallsFollowTheParallelAxisTheorem) {
  const auto m =
      clumplib::sphere_sum_mass({{Eigen::Vector3d(0, 0, 0), 1}, {Eigen::Vector3d(3, 0, 0), 2}}, 1);
  const double m1 = 4.0 / 3 * M_PI, m2 = 8 * m1, x = 3 * m2 / (m1 + m2);
  EXPECT_NEAR(m.centre_of_mass_m.x(), x, 1e-12);
  const double Iyy = 0.4 * m1 + m1 * x * x + 0.4 * m2 * 4 + m2 * (3 - x) * (3 - x);
  EXPECT_NEAR(m.inertia_kgm2(1, 1), Iyy, 1e-9);
  EXPECT_NEAR(m.inertia_kgm2(0, 0), 0.4 * m1 + 0.4 * m2 * 4, 1e-9);
}
