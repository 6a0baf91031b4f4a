// A settled bed in a box with frictionless sides: the floor carries its whole weight.
#include <gtest/gtest.h>

#include "dem_support.h"

TEST(SettledColumn, FloorForceEqualsTheWeightWithinHalfAPercent) {
  dem::World w(dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"},
                                                              {"kn_N_m", 1e5},
                                                              {"ks_N_m", 1e5},
                                                              {"damping_ratio", 0.5},
                                                              {"friction", 0.5}})),
               testdem::settings(5e-6));
  const double r = 0.005, L = 0.04;
  double weight = 0;
  int n = 0;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const double jitter = 1e-4 * ((i * 7 + j * 3 + k * 5) % 5 - 2);
        auto b = dem::sphere_body(
            {{Eigen::Vector3d::Zero(), r * (1 + 0.1 * ((i + j + k) % 3))}}, 2610,
            Eigen::Vector3d(0.007 + 0.013 * i + jitter, 0.007 + 0.013 * j, 0.008 + 0.014 * k));
        weight += b.mass.mass_kg * 9.81;
        w.add_body(b);
        ++n;
      }
  const int floor = w.add_wall(testdem::floor_plane(0.5));
  for (int a = 0; a < 2; ++a)
    for (double side : {0.0, L}) {
      dem::Wall s;
      s.kind = dem::Wall::Kind::plane;
      s.point_m = Eigen::Vector3d::Zero();
      s.point_m[a] = side;
      s.normal = Eigen::Vector3d::Zero();
      s.normal[a] = side == 0 ? 1 : -1;
      s.friction = 0.0;  // frictionless: the sides carry no weight
      w.add_wall(s);
    }
  w.run_until(0.6);
  ASSERT_LT(w.kinetic_energy_J(), 1e-9) << "settled";
  EXPECT_NEAR(w.walls()[floor].force_N.z() / -weight, 1.0, 0.005) << n << " spheres";
}
