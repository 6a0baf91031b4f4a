#include "meshio/mass_properties.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "meshio/make_rock.h"
#include "support/shapes.h"

using meshio::mass_properties;

TEST(MassProperties, UnitCubeHasVolumeOneAndMomentsOneSixth) {
  const auto mp = mass_properties(testshapes::box(1, 1, 1));
  EXPECT_NEAR(mp.volume_m3, 1.0, 1e-14);
  EXPECT_NEAR(mp.area_m2, 6.0, 1e-14);
  EXPECT_TRUE(mp.centroid_m.isApprox(Eigen::Vector3d(0.5, 0.5, 0.5), 1e-14));
  // Cube of side a, density 1: I = a^5 / 6 about every axis through the centroid.
  EXPECT_TRUE(mp.inertia_per_density_m5.isApprox(Eigen::Matrix3d::Identity() / 6.0, 1e-13));
  EXPECT_NEAR(mp.equivalent_diameter_m, std::cbrt(6.0 / M_PI), 1e-14);
}

TEST(MassProperties, BoxMomentsAreVolumeTimesSumOfSquaresOverTwelve) {
  const double a = 0.3, b = 0.2, c = 0.05;
  const auto mp = mass_properties(testshapes::box(a, b, c));
  const double V = a * b * c;
  EXPECT_NEAR(mp.volume_m3, V, 1e-15);
  // I_xx = V (b^2 + c^2) / 12 etc.; off-diagonals vanish for an axis-aligned box.
  EXPECT_NEAR(mp.inertia_per_density_m5(0, 0), V * (b * b + c * c) / 12, 1e-16);
  EXPECT_NEAR(mp.inertia_per_density_m5(1, 1), V * (a * a + c * c) / 12, 1e-16);
  EXPECT_NEAR(mp.inertia_per_density_m5(2, 2), V * (a * a + b * b) / 12, 1e-16);
  EXPECT_NEAR(mp.inertia_per_density_m5(0, 1), 0, 1e-18);
  // Principal dims sorted L >= I >= S are the edge lengths.
  EXPECT_TRUE(mp.principal_dims_m.isApprox(Eigen::Vector3d(a, b, c), 1e-12));
  // Ascending moments: smallest about the long axis x.
  EXPECT_NEAR(mp.principal_moments_per_density_m5[0], V * (b * b + c * c) / 12, 1e-16);
  EXPECT_NEAR(std::abs(mp.principal_axes(0, 0)), 1.0, 1e-12);
}

TEST(MassProperties, RegularTetrahedronMomentIsVolumeTimesEdgeSquaredOverTwenty) {
  const double a = 0.04;
  const auto mp = mass_properties(testshapes::regular_tetrahedron(a));
  const double V = a * a * a / (6 * std::sqrt(2.0));
  EXPECT_NEAR(mp.volume_m3 / V, 1.0, 1e-13);
  // Regular tetrahedron: isotropic, I = m a^2 / 20 about any centroidal axis.
  EXPECT_TRUE(
      mp.inertia_per_density_m5.isApprox(Eigen::Matrix3d::Identity() * V * a * a / 20, 1e-12));
  EXPECT_NEAR(mp.centroid_m.norm(), 0.0, 1e-15);
}

TEST(MassProperties, OctahedronMomentIsVolumeTimesRadiusSquaredOverFive) {
  const double a = 0.02;
  const auto mp = mass_properties(testshapes::octahedron(a));
  const double V = 4 * a * a * a / 3;
  EXPECT_NEAR(mp.volume_m3 / V, 1.0, 1e-13);
  // |x|+|y|+|z| <= a: E[x^2] = a^2/10, so I = V (a^2/10 + a^2/10).
  EXPECT_TRUE(
      mp.inertia_per_density_m5.isApprox(Eigen::Matrix3d::Identity() * V * a * a / 5, 1e-12));
}

// An inscribed icosphere polyhedron lies between the ball of its inscribed radius r_in and the
// ball of radius R. Volume and moment of inertia are monotone under set inclusion, so
//   (4/3) pi r_in^3 <= V <= (4/3) pi R^3 and (8/15) pi r_in^5 <= I <= (8/15) pi R^5,
// and both bounds close as the mesh is refined (r_in -> R, error O(h^2)).
TEST(MassProperties, SphereMeshLiesBetweenItsInscribedAndCircumscribedBalls) {
  const double R = 0.016;
  double previous_gap = 1;
  for (int level = 1; level <= 5; ++level) {
    const meshio::Mesh m = testshapes::icosphere(R, level);
    const auto mp = mass_properties(m);
    const double rin = testshapes::inscribed_radius(m);
    EXPECT_GE(mp.volume_m3, 4.0 / 3 * M_PI * std::pow(rin, 3));
    EXPECT_LE(mp.volume_m3, 4.0 / 3 * M_PI * std::pow(R, 3));
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(mp.principal_moments_per_density_m5[k], 8.0 / 15 * M_PI * std::pow(rin, 5));
      EXPECT_LE(mp.principal_moments_per_density_m5[k], 8.0 / 15 * M_PI * std::pow(R, 5));
    }
    const double gap = 1 - mp.volume_m3 / (4.0 / 3 * M_PI * R * R * R);
    EXPECT_LT(gap, previous_gap / 3.5);  // second order: each subdivision quarters h^2
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, 1e-3);
}

// An ellipsoid mesh is the affine image (a, b, c) of the sphere mesh, so it lies between the
// ellipsoids of axes t (a, b, c) for t = r_in / R and t = 1, with V = (4/3) pi abc t^3 and
// I_xx = V (b^2 + c^2) / 5 t^2.
TEST(MassProperties, EllipsoidMeshLiesBetweenItsBoundingEllipsoids) {
  const double a = 0.03, b = 0.02, c = 0.01;
  const meshio::Mesh s = testshapes::icosphere(1.0, 5);
  const double t = testshapes::inscribed_radius(s);
  const meshio::Mesh e =
      testshapes::transformed(s, Eigen::Vector3d(a, b, c).asDiagonal(), Eigen::Vector3d::Zero());
  const auto mp = mass_properties(e);
  const double V1 = 4.0 / 3 * M_PI * a * b * c;
  EXPECT_GE(mp.volume_m3, V1 * t * t * t);
  EXPECT_LE(mp.volume_m3, V1);
  const Eigen::Vector3d I1(V1 * (b * b + c * c) / 5, V1 * (a * a + c * c) / 5,
                           V1 * (a * a + b * b) / 5);
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(mp.inertia_per_density_m5(k, k), I1[k] * std::pow(t, 5));
    EXPECT_LE(mp.inertia_per_density_m5(k, k), I1[k]);
  }
  EXPECT_TRUE(mp.principal_dims_m.isApprox(Eigen::Vector3d(2 * a, 2 * b, 2 * c), 1e-9));
}

TEST(MassProperties, VolumeAndMomentsAreInvariantUnderRotationAndTranslation) {
  meshio::RockShape shape;
  shape.elongation = 0.6;
  shape.flatness = 0.5;
  const meshio::Mesh rock = meshio::make_rock(shape, 7);
  const auto mp0 = mass_properties(rock);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(326.2, -136.9, 380.6);  // as far out as a real scan's coordinates
  const auto mp1 = mass_properties(testshapes::transformed(rock, R, t));
  EXPECT_NEAR(mp1.volume_m3 / mp0.volume_m3, 1.0, 1e-10);
  EXPECT_TRUE((mp1.centroid_m - (R * mp0.centroid_m + t)).norm() < 1e-12);
  EXPECT_TRUE(
      mp1.inertia_per_density_m5.isApprox(R * mp0.inertia_per_density_m5 * R.transpose(), 1e-8));
  EXPECT_TRUE(
      mp1.principal_moments_per_density_m5.isApprox(mp0.principal_moments_per_density_m5, 1e-8));
  EXPECT_TRUE(mp1.principal_dims_m.isApprox(mp0.principal_dims_m, 1e-8));
}

TEST(MassProperties, PrincipalAxesFormARightHandedFrameThatDiagonalisesTheTensor) {
  const meshio::Mesh rock = meshio::make_rock({}, 11);
  const auto mp = mass_properties(rock);
  const Eigen::Matrix3d& A = mp.principal_axes;
  EXPECT_NEAR(A.determinant(), 1.0, 1e-12);
  const Eigen::Matrix3d D = A.transpose() * mp.inertia_per_density_m5 * A;
  EXPECT_TRUE(D.isApprox(Eigen::Matrix3d(mp.principal_moments_per_density_m5.asDiagonal()), 1e-10));
  EXPECT_LE(mp.principal_moments_per_density_m5[0], mp.principal_moments_per_density_m5[1]);
  EXPECT_LE(mp.principal_moments_per_density_m5[1], mp.principal_moments_per_density_m5[2]);
}
