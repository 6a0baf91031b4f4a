// A thin tube (a two-sided cylinder wall) as placed in a bed to form a tunnel: particles rest on
// its outer surface, or inside it, and fall when it is pulled out along its axis.
#include <gtest/gtest.h>

#include "dem_support.h"

namespace {

constexpr double kKn = 1e5, kR = 0.0075, kr = 0.01, kRho = 2610;

// A tube of radius R along `axis` through (0, 0, 0.1) from -0.2 to axial_max_m, and a floor.
dem::World world_with_tube(Eigen::Vector3d axis, double axial_max_m = 0.2, double R = kR) {
  dem::World w(dem::ContactLaw::from_params(testdem::contact(
                   {{"normal", "linear"}, {"kn_N_m", kKn}, {"damping_ratio", 0.7}})),
               testdem::settings(0));
  dem::Wall tube;
  tube.kind = dem::Wall::Kind::cylinder;
  tube.two_sided = true;
  tube.name = "tube";
  tube.point_m = Eigen::Vector3d(0, 0, 0.1);
  tube.normal = axis;
  tube.radius_m = R;
  tube.axial_min_m = -0.2;
  tube.axial_max_m = axial_max_m;
  tube.friction = 0.5;
  w.add_wall(tube);
  w.add_wall(testdem::floor_plane());
  return w;
}

}  // namespace

TEST(TubeWall, ASphereRestingOnAHorizontalTubeSitsItsWeightOverKnBelowContact) {
  dem::World w = world_with_tube(Eigen::Vector3d::UnitX());
  w.add_body(dem::sphere_body({{Eigen::Vector3d::Zero(), kr}}, kRho,
                              Eigen::Vector3d(0, 0, 0.1 + kR + kr + 1e-4)));
  w.run_until(0.5);
  const double mg = testdem::sphere_mass(kr, kRho) * 9.81;
  // On the tube's top line the contact is vertical: overlap mg / kn.
  EXPECT_NEAR(w.bodies()[0].x.z(), 0.1 + kR + kr - mg / kKn, 1e-6);
  EXPECT_NEAR(w.walls()[0].force_N.z(), -mg, 1e-3 * mg);
}

TEST(TubeWall, ASphereInsideATubeRestsOnItsInnerSurface) {
  // The tube's axis horizontal along x, the sphere smaller than the tube inside it.
  dem::World w = world_with_tube(Eigen::Vector3d::UnitX(), 0.2, 0.05);
  w.add_body(dem::sphere_body({{Eigen::Vector3d::Zero(), kr}}, kRho, Eigen::Vector3d(0, 0, 0.1)));
  w.run_until(0.5);
  const double mg = testdem::sphere_mass(kr, kRho) * 9.81;
  EXPECT_NEAR(w.bodies()[0].x.z(), 0.1 - 0.05 + kr - mg / kKn, 1e-6);
}

TEST(TubeWall, ATubePulledOutAlongItsAxisLetsTheSphereOnItFallToTheFloor) {
  // The tube ends at x = 0.05; pulled towards -x at 0.5 m/s its end passes under the sphere
  // (at x = 0) after 0.1 s. The sphere then falls 0.1 + R m onto the floor (no contact with the
  // tube's end).
  dem::World w = world_with_tube(Eigen::Vector3d::UnitX(), 0.05);
  w.walls()[0].motion.velocity_m_s = Eigen::Vector3d(-0.5, 0, 0);
  w.walls()[0].friction = 0;  // so that the tube does not drag the sphere along
  w.add_body(dem::sphere_body({{Eigen::Vector3d::Zero(), kr}}, kRho,
                              Eigen::Vector3d(0, 0, 0.1 + kR + kr - 1e-5)));
  w.run_until(0.09);
  EXPECT_GT(w.bodies()[0].x.z(), 0.1 + kR);  // still on the tube
  w.run_until(0.6);
  const double mg = testdem::sphere_mass(kr, kRho) * 9.81;
  EXPECT_NEAR(w.bodies()[0].x.z(), kr - mg / kKn, 1e-5);  // on the floor
}

TEST(TubeWall, ATubeStartingToSlideUnderASphereSetsItRollingAtTwoSeventhsOfItsSpeed) {
  // As the tunnel experiment withdraws a tube: at t0 the standing tube ends and a copy moving
  // at V = 0.5 m/s along the axis begins where it stands. Friction on the sphere's lowest point
  // speeds it up and spins it until it rolls without slipping: m v = F t and
  // (2/5) m r^2 w = F r t with v + w r = V give v = 2 V / 7 (a ball dropped on a belt).
  dem::World w(
      dem::ContactLaw::from_params(testdem::contact(
          {{"normal", "linear"}, {"kn_N_m", kKn}, {"damping_ratio", 0.7}, {"ks_N_m", kKn}})),
      testdem::settings(0));
  {
    dem::World base = world_with_tube(Eigen::Vector3d::UnitX(), 0.5);
    w.add_wall(base.walls()[0]);
  }
  w.walls()[0].friction = 0.85;
  w.add_body(dem::sphere_body({{Eigen::Vector3d::Zero(), kr}}, kRho,
                              Eigen::Vector3d(0, 0, 0.1 + kR + kr - 1e-5)));
  w.run_until(0.2);
  const double t0 = w.time_s();
  dem::Wall moving = w.walls()[0];
  w.walls()[0].end_s = t0;
  moving.motion.velocity_m_s = Eigen::Vector3d(0.5, 0, 0);
  moving.point_m -= moving.motion.velocity_m_s * t0;
  moving.start_s = t0;
  w.add_wall(moving);
  w.run_until(t0 + 0.2);
  EXPECT_NEAR(w.bodies()[0].v.x(), 2.0 / 7.0 * 0.5, 1e-3);
}
