// Static walls are found through lists built with the neighbour list; a wall moved or replaced
// by hand between steps (a servo lid, doors swapped) must still be felt at once.
#include <gtest/gtest.h>

#include "dem_support.h"

namespace {

dem::Wall square(double z) {
  dem::Wall w;
  w.kind = dem::Wall::Kind::triangles;
  const Eigen::Vector3d a(-1, -1, z), b(1, -1, z), c(1, 1, z), d(-1, 1, z);
  w.triangles = {{a, b, c}, {a, c, d}};
  return w;
}

}  // namespace

TEST(WallLists, ATriangleWallReplacedInPlaceCarriesTheBodyAtItsNewHeight) {
  dem::World w(dem::ContactLaw::from_params(testdem::contact(
                   {{"normal", "linear"}, {"kn_N_m", 1e5}, {"damping_ratio", 0.5}})),
               testdem::settings(0));
  w.add_wall(square(0));
  w.add_body(
      dem::sphere_body({{Eigen::Vector3d::Zero(), 0.01}}, 2610, Eigen::Vector3d(0, 0, 0.0099)));
  w.run_until(0.2);
  EXPECT_NEAR(w.bodies()[0].x.z(), 0.01, 2e-4);
  // Raise the floor by 3 mm in steps of 0.3 mm, replacing its triangles each time.
  for (int k = 1; k <= 10; ++k) {
    w.walls()[0].triangles = square(0.0003 * k).triangles;
    w.run_until(w.time_s() + 0.02);
  }
  w.run_until(w.time_s() + 0.2);
  EXPECT_NEAR(w.bodies()[0].x.z(), 0.013, 2e-4);
}

TEST(WallLists, APlaneLidMovedByHandPushesTheBodyDown) {
  dem::World w(dem::ContactLaw::from_params(testdem::contact(
                   {{"normal", "linear"}, {"kn_N_m", 1e5}, {"damping_ratio", 0.5}})),
               testdem::settings(0, Eigen::Vector3d::Zero()));
  w.add_wall(testdem::floor_plane());
  dem::Wall lid = testdem::floor_plane(0.5, 0.021);
  lid.normal = -Eigen::Vector3d::UnitZ();
  const int id = w.add_wall(lid);
  w.add_body(
      dem::sphere_body({{Eigen::Vector3d::Zero(), 0.01}}, 2610, Eigen::Vector3d(0, 0, 0.0105)));
  w.run_until(0.05);
  for (int k = 0; k < 40; ++k) {
    w.walls()[id].point_m.z() -= 0.00005;  // from 21 mm down to 19 mm above the floor
    w.run_until(w.time_s() + 0.01);
  }
  w.run_until(w.time_s() + 0.1);
  // A 20 mm sphere between walls 19 mm apart: 1 mm of overlap, half at each wall, so it sits at
  // 9.5 mm and presses the lid with kn * 0.5 mm.
  EXPECT_NEAR(w.bodies()[0].x.z(), 0.0095, 1e-5);
  EXPECT_NEAR(w.walls()[id].force_N.z(), 1e5 * 0.0005, 1.0);
}
