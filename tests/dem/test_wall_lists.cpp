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

namespace {

dem::Wall quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
               const Eigen::Vector3d& d) {
  dem::Wall w;
  w.kind = dem::Wall::Kind::triangles;
  w.friction = 0.4;
  w.triangles = {{a, b, c}, {a, c, d}};
  return w;
}

// A square funnel (a hopper's cone: inclined triangles whose boxes hold spheres far from them)
// from a 40 mm outlet at z = 0 to 120 mm across at z = 40 mm, straight sides above, a floor
// below; three-sphere clumps and lone spheres poured in from a lattice above it. Returns the
// largest force any cone wall felt.
double pour_through_funnel(dem::World& w) {
  const double B = 0.02, T = 0.06, H = 0.04, top = 0.2;
  w.add_wall(quad({-B, -B, 0}, {B, -B, 0}, {T, -T, H}, {-T, -T, H}));
  w.add_wall(quad({B, -B, 0}, {B, B, 0}, {T, T, H}, {T, -T, H}));
  w.add_wall(quad({B, B, 0}, {-B, B, 0}, {-T, T, H}, {T, T, H}));
  w.add_wall(quad({-B, B, 0}, {-B, -B, 0}, {-T, -T, H}, {-T, T, H}));
  w.add_wall(quad({-T, -T, H}, {T, -T, H}, {T, -T, top}, {-T, -T, top}));
  w.add_wall(quad({T, -T, H}, {T, T, H}, {T, T, top}, {T, -T, top}));
  w.add_wall(quad({T, T, H}, {-T, T, H}, {-T, T, top}, {T, T, top}));
  w.add_wall(quad({-T, T, H}, {-T, -T, H}, {-T, -T, top}, {-T, T, top}));
  w.add_wall(testdem::floor_plane(0.4, -0.05));
  for (int n = 0; n < 120; ++n) {
    const int i = n % 6, j = (n / 6) % 6, k = n / 36;
    const Eigen::Vector3d at(-0.045 + 0.018 * i + 1e-4 * (n % 3), -0.045 + 0.018 * j,
                             0.07 + 0.02 * k);
    const std::vector<clumplib::Sphere> s = testdem::sphere_or_clump(n % 2, 0.003);
    w.add_body(dem::sphere_body(s, 2610, at));
  }
  double most = 0;
  for (int k = 1; k <= 40; ++k) {
    w.run_until(0.01 * k);
    for (int c = 0; c < 4; ++c) most = std::max(most, w.walls()[c].force_N.norm());
  }
  return most;
}

}  // namespace

TEST(WallLists, AFunnelsWallsListedNearTheSpheresGiveTheContactsOfCheckingEverySphere) {
  // The lists leave out spheres beyond radius + skin of a wall's triangles; a sphere moves less
  // than the skin between rebuilds, so none of them could touch: the same contacts in the same
  // order as checking every sphere against every triangle each step, so the same bits.
  dem::WorldSettings s = testdem::settings(2e-5);
  const dem::Params law = testdem::contact({{"normal", "linear"},
                                            {"kn_N_m", 2e4},
                                            {"ks_N_m", 2e4},
                                            {"damping_ratio", 0.2},
                                            {"friction", 0.5}});
  dem::World listed(dem::ContactLaw::from_params(law), s);
  s.wall_lists = false;
  dem::World every(dem::ContactLaw::from_params(law), s);
  const double force_listed = pour_through_funnel(listed);
  const double force_every = pour_through_funnel(every);
  EXPECT_GT(force_listed, 0.01);  // the cone carried clumps: the walls were in contact
  EXPECT_EQ(force_listed, force_every);
  int below = 0;
  for (size_t i = 0; i < listed.bodies().size(); ++i) {
    const dem::Body &a = listed.bodies()[i], &b = every.bodies()[i];
    EXPECT_TRUE(a.x == b.x && a.v == b.v && a.L == b.L && a.q.coeffs() == b.q.coeffs())
        << "body " << i;
    below += a.x.z() < 0;
  }
  EXPECT_GT(below, 10);  // and it flowed through the outlet
  EXPECT_GT(static_cast<int>(listed.bodies().size()) - below, 0);  // ... with some held back
}
