// The angle of repose read off piles of known shape (dem/pile_angle.h).
#include "dem/pile_angle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "dem_support.h"

namespace {

constexpr double kSide_m = 0.3, kRadius_m = 0.006;

// A pile whose upper envelope follows surface(x, y): spheres a radius apart, each with its top on
// the surface, and a layer under them (as in a pile, the surface is the top of a bed).
dem::World pile(const std::function<double(double, double)>& surface) {
  dem::World w(
      dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"}, {"kn_N_m", 1e5}})),
      testdem::settings(0));
  for (double x = kRadius_m; x < kSide_m; x += kRadius_m)
    for (double y = kRadius_m; y < kSide_m; y += kRadius_m) {
      const double z = surface(x, y);
      if (z < 2 * kRadius_m) continue;
      for (double depth : {kRadius_m, 3 * kRadius_m})
        w.add_body(dem::sphere_body({{Eigen::Vector3d::Zero(), kRadius_m}}, 2610,
                                    Eigen::Vector3d(x, y, z - depth)));
    }
  w.prepare();  // places the spheres
  return w;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double a : v) s += a;
  return s / v.size();
}

}  // namespace

TEST(PileAngle, APyramidsFlanksReadItsSlopeOnEveryHalfFlank) {
  // A pile with its four flanks at theta, meeting in a point over the centre (the pile a box
  // leaves when its sides come off).
  for (double theta_deg : {20.0, 36.0}) {
    const double t = std::tan(theta_deg * M_PI / 180), a = kSide_m / 2;
    const dem::World w = pile([&](double x, double y) {
      return 2 * kRadius_m + t * (a - std::max(std::abs(x - a), std::abs(y - a)));
    });
    const dem::PileAngles p = dem::pile_angle(w, kSide_m);
    ASSERT_EQ(p.angles_deg.size(), 8u);
    for (double got : p.angles_deg) EXPECT_NEAR(got, theta_deg, 0.5) << theta_deg;
  }
}

TEST(PileAngle, AConesFlanksReadWithinAFewPercentOfItsSlope) {
  const double theta_deg = 30, t = std::tan(theta_deg * M_PI / 180), a = kSide_m / 2;
  const dem::World w =
      pile([&](double x, double y) { return 2 * kRadius_m + t * (a - std::hypot(x - a, y - a)); });
  const dem::PileAngles p = dem::pile_angle(w, kSide_m);
  ASSERT_EQ(p.angles_deg.size(), 8u);
  EXPECT_NEAR(mean(p.angles_deg), theta_deg, 0.05 * theta_deg);
}

TEST(PileAngle, ASpheresFallenBelowThePlatformAndBarePlatformAreNotSurface) {
  // A flat layer over half the platform reads as level ground, and a heap of spheres that fell
  // off (below the platform) is not part of the pile.
  const double a = kSide_m / 2;
  dem::World w = pile([&](double x, double) { return x < a ? 3 * kRadius_m : 0.0; });
  for (double y = 0.05; y < 0.3; y += 0.02)
    w.add_body(dem::sphere_body({{Eigen::Vector3d::Zero(), kRadius_m}}, 2610,
                                Eigen::Vector3d(0.25, y, -0.5 + y)));
  w.prepare();
  const dem::PileAngles p = dem::pile_angle(w, kSide_m);
  ASSERT_FALSE(p.angles_deg.empty());
  for (double got : p.angles_deg) EXPECT_LT(got, 1.0);
}
