// centred_body: spheres about the chosen mass model's centre of mass, with its inertia.
#include "clumplib/centred_body.h"

#include <gtest/gtest.h>

TEST(CentredBody, SpheresAreShiftedToTheModelsCentreOfMassAndTheAxesAreItsPrincipalAxes) {
  clumplib::Clump c;
  c.spheres.resize(2);
  c.spheres[0].centre_m = {0.01, 0, 0}, c.spheres[1].centre_m = {0.03, 0, 0};
  c.spheres[0].radius_m = c.spheres[1].radius_m = 0.01;
  auto& m = c.mass_models[static_cast<int>(clumplib::MassModelKind::union_)];
  m.mass_kg = 1;
  m.centre_of_mass_m = {0.02, 0, 0};
  m.inertia_kgm2 << 2, 1, 0, 1, 2, 0, 0, 0, 5;
  const auto b = clumplib::centred_body(c, clumplib::MassModelKind::union_);
  EXPECT_DOUBLE_EQ(b.spheres[0].centre_m.x(), -0.01);
  EXPECT_DOUBLE_EQ(b.spheres[1].centre_m.x(), 0.01);
  EXPECT_NEAR(b.principal_moments_kgm2[0], 1, 1e-12);
  EXPECT_NEAR(b.principal_moments_kgm2[1], 3, 1e-12);
  EXPECT_NEAR(b.principal_moments_kgm2[2], 5, 1e-12);
  EXPECT_GT(b.principal_axes.determinant(), 0);
  const Eigen::Matrix3d back =
      b.principal_axes * b.principal_moments_kgm2.asDiagonal() * b.principal_axes.transpose();
  EXPECT_LT((back - b.inertia_kgm2).norm(), 1e-12);
}
