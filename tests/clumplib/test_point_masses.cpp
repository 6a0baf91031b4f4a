// point_masses: positive per-sphere masses that give the body's mass, centre of mass and (when
// asked) principal axes.
#include "clumplib/point_masses.h"

#include <gtest/gtest.h>

#include <random>

namespace {

std::vector<clumplib::Sphere> random_spheres(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.01, 0.01), r(0.002, 0.006);
  std::vector<clumplib::Sphere> s(n);
  for (auto& x : s) x.centre_m = {u(rng), 0.6 * u(rng), 0.3 * u(rng)}, x.radius_m = r(rng);
  return s;
}

}  // namespace

TEST(PointMasses, SumAndFirstMomentEqualTheBodysMassAndCentreOfMass) {
  const auto s = random_spheres(10, 3);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& x : s) mean += x.centre_m / s.size();
  const Eigen::Vector3d com = mean + Eigen::Vector3d(0.001, -0.0005, 0.0002);
  const auto m = clumplib::point_masses(s, 0.05, com);
  double sum = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < m.size(); ++i) {
    EXPECT_GT(m[i], 0);
    sum += m[i];
    first += m[i] * s[i].centre_m;
  }
  EXPECT_NEAR(sum, 0.05, 1e-15);
  EXPECT_LT((first / sum - com).norm(), 1e-12);
}

TEST(PointMasses, ASymmetricBodyKeepsVolumeProportionalMasses) {
  // Two equal spheres about their midpoint: the volume weights already meet the constraint.
  std::vector<clumplib::Sphere> s(2);
  s[0].centre_m = {-0.01, 0, 0}, s[1].centre_m = {0.01, 0, 0};
  s[0].radius_m = s[1].radius_m = 0.01;
  const auto m = clumplib::point_masses(s, 2.0, Eigen::Vector3d::Zero());
  EXPECT_NEAR(m[0], 1.0, 1e-14);
  EXPECT_NEAR(m[1], 1.0, 1e-14);
}

TEST(PointMasses, WithPrincipalAxesTheProductsOfInertiaVanishInThoseAxes) {
  const auto s = random_spheres(20, 7);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const auto m = clumplib::point_masses(s, 0.05, Eigen::Vector3d(0.0005, 0, 0), &R);
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < m.size(); ++i) {
    const Eigen::Vector3d d = R.transpose() * (s[i].centre_m - Eigen::Vector3d(0.0005, 0, 0));
    I += m[i] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  EXPECT_LT(std::abs(I(0, 1)) + std::abs(I(0, 2)) + std::abs(I(1, 2)), 1e-12 * I.trace());
}

TEST(PointMasses, ACentreOfMassOutsideTheSphereCentresCannotBeMatched) {
  std::vector<clumplib::Sphere> one(1);
  one[0].radius_m = 0.01;
  EXPECT_THROW(clumplib::point_masses(one, 1.0, Eigen::Vector3d(0.001, 0, 0)),
               std::invalid_argument);
  EXPECT_NO_THROW(clumplib::point_masses(one, 1.0, Eigen::Vector3d::Zero()));
}
