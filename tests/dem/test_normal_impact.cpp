// Normal impact of a sphere on a wall, against the closed forms of the linear spring-dashpot and
// of Hertz's contact.
#include <gtest/gtest.h>

#include "dem_support.h"

namespace {

struct Impact {
  double restitution, duration_s;
};

// A sphere (r = 1 cm, 2610 kg/m3) hits the floor at 1 m/s without gravity.
// duration: while the spheres overlap, or (push_only) while the wall pushes.
Impact impact(const dem::Params& contact, double dt, bool push_only = false) {
  dem::World w(dem::ContactLaw::from_params(contact),
               testdem::settings(dt, Eigen::Vector3d::Zero()));
  auto b =
      dem::sphere_body({{Eigen::Vector3d::Zero(), 0.01}}, 2610, Eigen::Vector3d(0, 0, 0.0100001));
  b.velocity_m_s = Eigen::Vector3d(0, 0, -1);
  w.add_body(b);
  w.add_wall(testdem::floor_plane(0.0));
  w.start();
  // The run ends when the overlap does; with the clamped dashpot the push ends before that.
  int touching = 0, started = 0;
  for (int i = 0; i < 2000000; ++i) {
    w.step();
    const bool overlap = w.contact_count() > 0;
    if (overlap) started = 1;
    if (push_only ? w.walls()[0].force_N.z() < 0 : overlap) ++touching;
    if (started && !overlap) break;
  }
  return {w.bodies()[0].v.z() / 1.0, touching * dt};
}

}  // namespace

// Linear spring-dashpot with the tensile dashpot force allowed: the contact is a damped
// oscillator of w0 = sqrt(k/m) ending when the overlap returns to zero, so
//   e = exp(-beta pi / sqrt(1 - beta^2)),  t_c = pi / (w0 sqrt(1 - beta^2)).
TEST(NormalImpact, LinearDashpotRestitutionAndDurationFollowTheDampedOscillator) {
  const double k = 1e5, m = testdem::sphere_mass(0.01, 2610), w0 = std::sqrt(k / m);
  for (double beta : {0.0, 0.05, 0.23, 0.5, 0.8}) {
    SCOPED_TRACE(beta);
    const auto r =
        impact(testdem::contact(
                   {{"normal", "linear"}, {"kn_N_m", k}, {"ks_N_m", k}, {"damping_ratio", beta}}),
               1e-6);
    const double e = std::exp(-beta * M_PI / std::sqrt(1 - beta * beta));
    const double tc = M_PI / (w0 * std::sqrt(1 - beta * beta));
    EXPECT_NEAR(r.restitution, e, 1e-2);
    EXPECT_NEAR(r.duration_s / tc, 1.0, 2e-3);
  }
}

// With the total normal force clamped at zero the contact ends earlier, when k d + c d' = 0:
// w_d t* = pi - atan(2 beta sqrt(1 - beta^2) / (1 - 2 beta^2)) (for beta < 1/sqrt 2), and
// e = -d'(t*) / v0 = exp(-beta w0 t*) (beta w0 sin(w_d t*) / w_d - cos(w_d t*)).
TEST(NormalImpact, ClampedDashpotEndsWhenTheForceVanishes) {
  const double k = 1e5, m = testdem::sphere_mass(0.01, 2610), w0 = std::sqrt(k / m);
  for (double beta : {0.05, 0.23, 0.5}) {
    SCOPED_TRACE(beta);
    const auto r = impact(testdem::contact({{"normal", "linear"},
                                            {"kn_N_m", k},
                                            {"ks_N_m", k},
                                            {"damping", "viscous_no_tension"},
                                            {"damping_ratio", beta}}),
                          1e-6, true);
    const double wd = w0 * std::sqrt(1 - beta * beta);
    const double ts =
        (M_PI - std::atan(2 * beta * std::sqrt(1 - beta * beta) / (1 - 2 * beta * beta))) / wd;
    const double e =
        std::exp(-beta * w0 * ts) * (beta * w0 * std::sin(wd * ts) / wd - std::cos(wd * ts));
    EXPECT_NEAR(r.restitution, e, 1e-2);
    EXPECT_NEAR(r.duration_s / ts, 1.0, 5e-3);
    EXPECT_GT(r.restitution,
              std::exp(-beta * M_PI / std::sqrt(1 - beta * beta)));  // less is lost than unclamped
  }
}

// Hertz (elastic): t_c = 2.8683 (m*^2 / (R* E*^2 v0))^(1/5), e = 1.
TEST(NormalImpact, HertzContactDurationFollowsHertzTheory) {
  const double E = 1e8, nu = 0.3, m = testdem::sphere_mass(0.01, 2610);
  const auto r = impact(testdem::contact({{"normal", "hertz_mindlin"},
                                          {"youngs_modulus_Pa", E},
                                          {"poisson_ratio", nu},
                                          {"damping", "none"}}),
                        2e-7);
  const double E_star = E / (2 * (1 - nu * nu));
  const double tc = 2.8683 * std::pow(m * m / (0.01 * E_star * E_star * 1.0), 0.2);
  EXPECT_NEAR(r.duration_s / tc, 1.0, 5e-3);
  EXPECT_NEAR(r.restitution, 1.0, 1e-3);
}
