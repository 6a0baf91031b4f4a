// Friction on an incline, momentum in collisions, rolling resistance: tiny worlds asserting a
// physical result.
#include <gtest/gtest.h>

#include "dem_support.h"

namespace {

// A flat clump of four touching spheres (a 2 x 2 plate) resting on the floor under gravity tilted
// by theta: the same as a floor tilted by theta. It cannot roll, so it sticks or slides.
double slide_acceleration(double theta, double mu) {
  const double g = 9.81, r = 0.005;
  dem::World w(
      dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"},
                                                     {"kn_N_m", 2e5},
                                                     {"ks_N_m", 2e5},
                                                     {"damping_ratio", 0.3},
                                                     {"friction", mu}})),
      testdem::settings(2e-6, Eigen::Vector3d(g * std::sin(theta), 0, -g * std::cos(theta))));
  std::vector<clumplib::Sphere> plate;
  for (int i = 0; i < 4; ++i)
    plate.push_back({Eigen::Vector3d((i & 1) ? r : -r, (i & 2) ? r : -r, 0), r});
  w.add_body(dem::sphere_body(plate, 2610, Eigen::Vector3d(0, 0, r * 0.999)));
  w.add_wall(testdem::floor_plane(mu));
  w.run_until(0.05);  // settle onto the floor
  const double t0 = w.time_s(), x0 = w.bodies()[0].x.x(), v0 = w.bodies()[0].v.x();
  w.run_until(0.15);
  const double T = w.time_s() - t0;
  // x = x0 + v0 T + a T^2 / 2
  return 2 * (w.bodies()[0].x.x() - x0 - v0 * T) / (T * T);
}

}  // namespace

TEST(Incline, ClumpSticksWhenTanThetaIsBelowMu) {
  EXPECT_NEAR(slide_acceleration(std::atan(0.3), 0.5), 0.0, 1e-3);
}

TEST(Incline, ClumpSlidesWithGTimesSinThetaMinusMuCosTheta) {
  const double mu = 0.3, theta = std::atan(0.6), g = 9.81;
  EXPECT_NEAR(slide_acceleration(theta, mu), g * (std::sin(theta) - mu * std::cos(theta)), 0.01);
}

TEST(Collisions, TwoSphereObliqueCollisionConservesMomentumAndAngularMomentum) {
  dem::World w(dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"},
                                                              {"kn_N_m", 1e5},
                                                              {"ks_N_m", 8e4},
                                                              {"damping_ratio", 0.2},
                                                              {"friction", 0.4}})),
               testdem::settings(1e-6, Eigen::Vector3d::Zero()));
  auto a = dem::sphere_body({{Eigen::Vector3d::Zero(), 0.01}}, 2610, Eigen::Vector3d(0, 0, 0));
  auto b = dem::sphere_body({{Eigen::Vector3d::Zero(), 0.006}}, 7800,
                            Eigen::Vector3d(0.03, 0.008, 0.002));
  a.velocity_m_s = Eigen::Vector3d(1.0, 0.2, 0);
  a.angular_velocity_rad_s = Eigen::Vector3d(0, 0, 30);
  b.velocity_m_s = Eigen::Vector3d(-0.5, 0, 0.1);
  w.add_body(a);
  w.add_body(b);
  auto momentum = [&] {
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), L = Eigen::Vector3d::Zero();
    for (const auto& body : w.bodies()) {
      p += body.mass_kg * body.v;
      L += body.x.cross(body.mass_kg * body.v) + body.L;
    }
    return std::make_pair(p, L);
  };
  const auto [p0, L0] = momentum();
  w.run_until(0.05);
  const auto [p1, L1] = momentum();
  EXPECT_LT((p1 - p0).norm(), 1e-12 * p0.norm() + 1e-15);
  EXPECT_LT((L1 - L0).norm(), 1e-10 * L0.norm() + 1e-15);
  EXPECT_GT((w.bodies()[1].v - b.velocity_m_s).norm(), 0.1) << "they did collide";
}

// A wall contact keeps no memory of an earlier one: a sphere that bounces off the floor, its
// shear spring loaded when it lifts off, bounces the second time exactly as a sphere starting
// where the first bounce left it, in a world that never saw the first. (Friction 10, the largest
// allowed, so that the spring is cut back to mu F_n only in the impact's last steps: it is left
// at 0.12 N, where a fresh spring gives 0.02 N in the first step. Kept history changes the second
// rebound's speed by 7e-4 m/s and its spin by 0.18 rad/s.)
TEST(Collisions, ASecondBounceOnTheFloorIsTheFirstBounceOfAFreshWorld) {
  const double r = 0.01, dt = 1e-6;
  auto world = [&] {
    auto w = std::make_unique<dem::World>(
        dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"},
                                                       {"kn_N_m", 1e5},
                                                       {"ks_N_m", 1e5},
                                                       {"damping_ratio", 0.0},
                                                       {"friction", 10.0}})),
        testdem::settings(dt));
    w->add_wall(testdem::floor_plane(10.0));
    return w;
  };
  auto touching = [](const dem::World& w) { return w.walls()[0].force_N.z() != 0; };
  // Steps until a contact has begun and ended; the largest shear force it had.
  auto bounce = [&](dem::World& w) {
    double shear_N = 0;
    while (!touching(w)) w.step();
    while (touching(w)) {
      shear_N = std::max(shear_N, w.walls()[0].force_N.head<2>().norm());
      w.step();
    }
    return shear_N;
  };
  auto a = world();
  auto spec =
      dem::sphere_body({{Eigen::Vector3d::Zero(), r}}, 2610, Eigen::Vector3d(0, 0, r + 0.001));
  spec.velocity_m_s = Eigen::Vector3d(0.2, 0, -0.3);
  a->add_body(spec);
  const double first_shear_N = bounce(*a);
  // Where the first bounce left it, into a fresh world.
  const dem::Body& b = a->bodies()[0];
  auto fresh = world();
  auto again = dem::sphere_body({{Eigen::Vector3d::Zero(), r}}, 2610, b.x);
  again.orientation = b.q;
  again.velocity_m_s = b.v;
  again.angular_velocity_rad_s = b.omega();
  fresh->add_body(again);
  const double second_shear_N = bounce(*a), fresh_shear_N = bounce(*fresh);
  const dem::Body &after = a->bodies()[0], &fresh_after = fresh->bodies()[0];
  EXPECT_GT(first_shear_N, 1.0);  // the spring did load (3.6 N at most)
  EXPECT_NEAR(second_shear_N, fresh_shear_N, 1e-6 * fresh_shear_N);
  EXPECT_LT((after.v - fresh_after.v).norm(), 1e-9);
  EXPECT_LT((after.omega() - fresh_after.omega()).norm(), 1e-6);
  EXPECT_GT(after.omega().norm(), 1.0);  // (the bounces do spin it)
}

// EPSD2 caps the rolling torque at mu_r R F_n = mu_r R m g. A sphere rolling without slip has
// kinetic energy 0.7 m v0^2, and the torque does work mu_r m g per metre rolled, so it stops
// after s = 0.7 v0^2 / (mu_r g).
TEST(RollingResistance, RollingSphereStopsWithinThePredictedDistance) {
  const double r = 0.01, v0 = 0.5, mu_r = 0.1, g = 9.81;
  dem::Params c = testdem::contact({{"normal", "linear"},
                                    {"kn_N_m", 1e5},
                                    {"ks_N_m", 1e5},
                                    {"damping_ratio", 0.3},
                                    {"friction", 0.8}});
  auto roll = std::make_shared<dem::Params>("test: /contact/rolling");
  roll->set("model", {std::string("epsd2"), "test: /contact/rolling/model"});
  roll->set("coefficient", {mu_r, "test: /contact/rolling/coefficient"});
  c.set("rolling", {roll, "test: /contact/rolling"});
  dem::World w(dem::ContactLaw::from_params(c), testdem::settings(2e-6));
  auto b = dem::sphere_body({{Eigen::Vector3d::Zero(), r}}, 2610,
                            Eigen::Vector3d(0, 0, r - 9.81 * testdem::sphere_mass(r, 2610) / 1e5));
  b.velocity_m_s = Eigen::Vector3d(v0, 0, 0);
  b.angular_velocity_rad_s = Eigen::Vector3d(0, v0 / r, 0);
  w.add_body(b);
  w.add_wall(testdem::floor_plane(0.8));
  w.run_until(1.0);
  // Stopped: what is left is the undamped EPSD2 spring rocking the sphere by a hair.
  EXPECT_LT(std::abs(w.bodies()[0].v.x()), 0.01 * v0) << "it stopped";
  EXPECT_NEAR(w.bodies()[0].x.x() / (0.7 * v0 * v0 / (mu_r * g)), 1.0, 0.03);
}

TEST(RollingResistance, WithoutItTheSphereRollsOn) {
  const double r = 0.01, v0 = 0.5;
  dem::World w(dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"},
                                                              {"kn_N_m", 1e5},
                                                              {"ks_N_m", 1e5},
                                                              {"damping_ratio", 0.3},
                                                              {"friction", 0.8}})),
               testdem::settings(2e-6));
  auto b = dem::sphere_body({{Eigen::Vector3d::Zero(), r}}, 2610, Eigen::Vector3d(0, 0, r - 1e-6));
  b.velocity_m_s = Eigen::Vector3d(v0, 0, 0);
  b.angular_velocity_rad_s = Eigen::Vector3d(0, v0 / r, 0);
  w.add_body(b);
  w.add_wall(testdem::floor_plane(0.8));
  w.run_until(0.2);
  EXPECT_NEAR(w.bodies()[0].v.x(), v0, 0.01);
}

// A hand that stops a body (World::stop_body, the roll-off's laying down) takes its velocity and
// its spin and nothing else: from there it falls from rest, x = x0 + g t^2 / 2 and v = g t
// (velocity Verlet is exact for a constant force), and turns no more.
TEST(StopBody, AStoppedBodyFallsFromRestAndTurnsNoMore) {
  const double g = 9.81, dt = 1e-5;
  dem::World w(dem::ContactLaw::from_params(
                   testdem::contact({{"normal", "linear"}, {"kn_N_m", 1e5}, {"ks_N_m", 1e5}})),
               testdem::settings(dt));
  auto b = dem::sphere_body(
      {{Eigen::Vector3d(0.004, 0, 0), 0.01}, {Eigen::Vector3d(-0.004, 0, 0), 0.01}}, 2610,
      Eigen::Vector3d(0, 0, 1));
  b.velocity_m_s = Eigen::Vector3d(2, -1, 3);
  b.angular_velocity_rad_s = Eigen::Vector3d(5, 7, -3);
  w.add_body(b);
  w.run_until(0.01);
  w.stop_body(0);
  EXPECT_EQ(w.bodies()[0].v.norm(), 0.0);
  EXPECT_EQ(w.bodies()[0].omega().norm(), 0.0);
  const Eigen::Vector3d x0 = w.bodies()[0].x;
  const Eigen::Quaterniond q0 = w.bodies()[0].q;
  const double t0 = w.time_s();
  w.run_until(t0 + 0.1);
  const double t = w.time_s() - t0;
  EXPECT_NEAR(w.bodies()[0].v.z(), -g * t, 1e-9);
  EXPECT_NEAR((w.bodies()[0].x - x0).z(), -0.5 * g * t * t, 1e-9);
  EXPECT_NEAR((w.bodies()[0].x - x0).head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(w.bodies()[0].q.angularDistance(q0), 0.0, 1e-12);
}
