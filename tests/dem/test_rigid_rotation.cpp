// Torque-free rotation of an asymmetric clump: angular momentum and energy are conserved over 1e5
// steps, and the body-frame angular velocity follows Euler's equations (integrated here
// independently with RK4 at a tenth of the step).
#include <gtest/gtest.h>

#include "dem_support.h"

TEST(RigidRotation, TorqueFreeAsymmetricClumpConservesAngularMomentumAndEnergyOver1e5Steps) {
  dem::World w(
      dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"}, {"kn_N_m", 1e5}})),
      testdem::settings(1e-5, Eigen::Vector3d::Zero()));
  // Three unequal, non-overlapping spheres: three distinct principal moments.
  auto spec = dem::sphere_body({{Eigen::Vector3d(0.03, 0, 0), 0.01},
                                {Eigen::Vector3d(-0.01, 0.02, 0), 0.008},
                                {Eigen::Vector3d(0, -0.01, 0.015), 0.006}},
                               2610);
  // Mostly about the intermediate axis with a perturbation: the unstable, tumbling case.
  spec.angular_velocity_rad_s = Eigen::Vector3d(0.5, 20, 1.0);
  w.add_body(spec);
  w.start();
  const dem::Body b0 = w.bodies()[0];
  const Eigen::Vector3d I = b0.principal_moments_kgm2;
  ASSERT_GT(I[1] - I[0], 0.05 * I[0]);
  ASSERT_GT(I[2] - I[1], 0.05 * I[1]);
  const double E0 = b0.kinetic_energy_J();
  const Eigen::Vector3d L0 = b0.L;
  // Euler's equations in the body frame: I w' = (I w) x w.
  Eigen::Vector3d wb = b0.q.conjugate() * b0.omega();
  auto f = [&](const Eigen::Vector3d& om) -> Eigen::Vector3d {
    return (I.cwiseProduct(om)).cross(om).cwiseQuotient(I);
  };
  const int steps = 100000;
  const double h = 1e-6;
  for (int s = 0; s < steps; ++s) {
    w.step();
    for (int k = 0; k < 10; ++k) {
      const Eigen::Vector3d k1 = f(wb), k2 = f(wb + 0.5 * h * k1), k3 = f(wb + 0.5 * h * k2),
                            k4 = f(wb + h * k3);
      wb += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  const dem::Body& b1 = w.bodies()[0];
  EXPECT_LT((b1.L - L0).norm(), 1e-12 * L0.norm());
  EXPECT_NEAR(b1.kinetic_energy_J() / E0, 1.0, 1e-4);
  const Eigen::Vector3d wdem = b1.q.conjugate() * b1.omega();
  EXPECT_LT((wdem - wb).norm(), 0.01 * wb.norm())
      << "dem " << wdem.transpose() << " vs Euler " << wb.transpose();
}

// The pass over the bodies turns clumps side by side (World::drift_bodies, several chains at
// once): each clump must get the bits it gets alone. Eight tumbling clumps in free fall, no
// contacts, one of them not turning (the group falls back to one at a time), against each in a
// world of its own: positions, velocities, angular momenta and orientations the same to the bit.
TEST(RigidRotation, ClumpsTurnedSideBySideGetTheBitsOfEachAlone) {
  auto make = [] {
    return dem::World(
        dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"}, {"kn_N_m", 1e5}})),
        testdem::settings(1e-5, Eigen::Vector3d(0, 0, -9.81)));
  };
  auto spec = [](int k) {
    auto s = dem::sphere_body({{Eigen::Vector3d(0.03, 0, 0), 0.01},
                               {Eigen::Vector3d(-0.01, 0.02 + 0.002 * k, 0), 0.008},
                               {Eigen::Vector3d(0, -0.01, 0.015), 0.006}},
                              2610, Eigen::Vector3d(0.2 * k, 0, 0));
    s.angular_velocity_rad_s =
        k == 5 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.5 + k, 20 - 2 * k, 1.0 + 0.3 * k);
    s.velocity_m_s = Eigen::Vector3d(0, 0.1 * k, 0);
    return s;
  };
  constexpr int kClumps = 8, kSteps = 2000;
  dem::World all = make();
  for (int k = 0; k < kClumps; ++k) all.add_body(spec(k));
  all.advance(kSteps);
  for (int k = 0; k < kClumps; ++k) {
    dem::World alone = make();
    alone.add_body(spec(k));
    alone.advance(kSteps);
    const dem::Body &a = all.bodies()[k], &b = alone.bodies()[0];
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(a.x[d], b.x[d]) << k;
      EXPECT_EQ(a.v[d], b.v[d]) << k;
      EXPECT_EQ(a.L[d], b.L[d]) << k;
    }
    EXPECT_EQ(a.q.coeffs(), b.q.coeffs()) << k;
  }
}
