// The solver refuses what it cannot run, with a reason.
#include <gtest/gtest.h>

#include "dem/dem_error.h"
#include "dem_support.h"

TEST(SolverErrors, TimeStepAboveCriticalIsRefused) {
  dem::World w(
      dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"}, {"kn_N_m", 1e6}})),
      testdem::settings(1e-2));
  w.add_body(
      dem::sphere_body({{Eigen::Vector3d::Zero(), 0.01}}, 2610, Eigen::Vector3d(0, 0, 0.02)));
  try {
    w.start();
    FAIL();
  } catch (const dem::DemError& e) {
    EXPECT_NE(std::string(e.what()).find("above the critical step"), std::string::npos) << e.what();
  }
}

TEST(SolverErrors, DeepOverlapStopsTheRunNamingTheLikelyCause) {
  dem::World w(
      dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"}, {"kn_N_m", 1e5}})),
      testdem::settings(1e-6, Eigen::Vector3d::Zero()));
  w.add_body(dem::sphere_body({{Eigen::Vector3d::Zero(), 0.01}}, 2610, Eigen::Vector3d(0, 0, 0)));
  w.add_body(
      dem::sphere_body({{Eigen::Vector3d::Zero(), 0.01}}, 2610, Eigen::Vector3d(0.005, 0, 0)));
  try {
    w.start();
    FAIL();
  } catch (const dem::DemError& e) {
    EXPECT_NE(std::string(e.what()).find("overlap of"), std::string::npos);
    EXPECT_NE(e.hint().find("created overlapping"), std::string::npos);
  }
}

TEST(ContactLaw, UnknownModelsAndMissingCoefficientsNameTheKey) {
  auto msg = [](const dem::Params& p) {
    try {
      dem::ContactLaw::from_params(p);
    } catch (const dem::DemError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(msg(testdem::contact({{"normal", "springy"}, {"kn_N_m", 1.0}})),
            "test: /contact/normal: unknown normal model 'springy'");
  EXPECT_EQ(msg(testdem::contact({{"normal", "linear"}})),
            "test: /contact: the normal model 'linear' needs 'kn_N_m'");
  EXPECT_EQ(msg(testdem::contact({{"normal", "linear"}, {"kn_N_m", -5.0}})),
            "test: /contact/kn_N_m: 'kn_N_m' must be positive");
  EXPECT_EQ(msg(testdem::contact(
                {{"normal", "linear"}, {"kn_N_m", 5.0}, {"ks_N_m", 5.0}, {"friction", -0.1}})),
            "test: /contact/friction: friction must not be negative");
}

// One invariant over every registered sub-model: with no overlap history and the bodies moving
// apart, no model pulls (the elastic force is never attractive).
TEST(ContactLaw, EveryNormalModelRepelsAndEveryModelHasANoneInItsSlot) {
  for (dem::Slot s :
       {dem::Slot::normal, dem::Slot::damping, dem::Slot::tangential, dem::Slot::rolling}) {
    bool none = false;
    for (const auto& m : dem::contact_registry())
      if (m.slot == s && std::string(m.name) == "none") none = true;
    EXPECT_TRUE(none);
  }
  for (const auto& m : dem::contact_registry()) {
    if (m.slot != dem::Slot::normal) continue;
    std::vector<double> coef;
    for (const auto& c : m.coefficients) coef.push_back(c.required ? 1e7 : c.fallback);
    dem::ContactInput in;
    in.overlap_m = 1e-4;
    in.radius_eff_m = 0.005;
    const auto out = m.normal(in, coef.data());
    EXPECT_GE(out.force_N, 0) << m.name;
    EXPECT_GE(out.stiffness_N_m, 0) << m.name;
  }
}
