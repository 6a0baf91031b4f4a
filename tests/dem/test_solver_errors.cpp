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

// A 10 mm sphere of 2610 kg/m3 weighs m g = 0.107 N. On a 2 N/m spring its weight alone would
// press it 54 mm into the floor, five radii; on 20 N/m, 5.4 mm, 54 % of its radius. Either way
// the detector stops the fall, and the error says the contact is too soft (and is the contact
// law's, not the run's). On 1e5 N/m the weight presses it 1.1 um in (0.01 %): a sphere started
// 6 mm inside the floor there has the usual causes.
TEST(SolverErrors, AContactTooSoftToCarryABodysWeightIsNamedAsTheCauseOfADeepOverlap) {
  auto fall = [](double kn_N_m, double z_m) {
    dem::World w(
        dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"}, {"kn_N_m", kn_N_m}})),
        testdem::settings(1e-5));
    w.add_wall(testdem::floor_plane());
    w.add_body(
        dem::sphere_body({{Eigen::Vector3d::Zero(), 0.01}}, 2610, Eigen::Vector3d(0, 0, z_m)));
    try {
      w.run_until(1.0);
    } catch (const dem::DemError& e) {
      return e;
    }
    return dem::DemError("no error");
  };
  const dem::DemError soft = fall(2.0, 0.0099);
  EXPECT_NE(std::string(soft.what()).find("overlap of"), std::string::npos) << soft.what();
  EXPECT_NE(soft.hint().find("too soft for the load"), std::string::npos) << soft.hint();
  EXPECT_NE(soft.hint().find("more than its radius"), std::string::npos) << soft.hint();
  EXPECT_EQ(soft.source(), dem::DemError::Source::contact_law);
  const dem::DemError softer = fall(20.0, 0.0099);
  EXPECT_NE(softer.hint().find("by 54 % of its radius"), std::string::npos) << softer.hint();
  const dem::DemError stiff = fall(1e5, 0.004);
  EXPECT_NE(std::string(stiff.what()).find("overlap of"), std::string::npos) << stiff.what();
  EXPECT_EQ(stiff.hint().find("too soft"), std::string::npos) << stiff.hint();
  EXPECT_NE(stiff.hint().find("started inside the wall"), std::string::npos) << stiff.hint();
  EXPECT_EQ(stiff.source(), dem::DemError::Source::unspecified);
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
  // A shear spring a thousand times off the normal one is a unit slip (a millinewton per metre
  // beside kn left a tester of wall friction 0.85 reading 0.005).
  EXPECT_EQ(msg(testdem::contact({{"normal", "linear"}, {"kn_N_m", 6.2e5}, {"ks_N_m", 1e-3}})),
            "test: /contact/ks_N_m: ks_N_m is 1.6129e-09 times kn_N_m, beyond 1e-3 to 1e3");
  EXPECT_EQ(msg(testdem::contact({{"normal", "linear"}, {"kn_N_m", 6.2e5}, {"ks_N_m", 6.2e4}})),
            "accepted");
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

// A dumbbell given far too little rotational inertia: its rotation about the contact is much
// faster than the step the (mass-based) critical estimate allows, so the integration pumps
// energy in. The energy detector stops it, before any NaN, naming the likely cause.
TEST(SolverErrors, EnergyGrowthBeyondWhatTheSystemCanHaveStopsTheRun) {
  dem::World w(dem::ContactLaw::from_params(testdem::contact(
                   {{"normal", "linear"}, {"kn_N_m", 1e5}, {"ks_N_m", 1e5}, {"friction", 0.5}})),
               testdem::settings(0));
  w.add_wall(testdem::floor_plane());
  dem::BodySpec b = dem::sphere_body(
      {{Eigen::Vector3d(-0.01, 0, 0), 0.005}, {Eigen::Vector3d(0.01, 0, 0), 0.005}}, 2610,
      Eigen::Vector3d(0, 0, 0.0049));
  b.mass.inertia_kgm2 *= 1e-4;  // not a physical body: the test of the detector
  b.angular_velocity_rad_s = Eigen::Vector3d(0, 1, 0);
  w.add_body(b);
  try {
    w.run_until(0.5);
    FAIL() << "no blow-up detected";
  } catch (const dem::DemError& e) {
    EXPECT_NE(std::string(e.what()).find("energy blow-up"), std::string::npos) << e.what();
    EXPECT_NE(e.hint().find("small inertia"), std::string::npos);
  }
}

// The detector's budget counts the work of moving walls: a floor pushing a resting body up at
// constant speed adds energy legitimately, and the run goes on.
TEST(SolverErrors, WorkOfAMovingWallIsNotABlowUp) {
  dem::World w(dem::ContactLaw::from_params(testdem::contact(
                   {{"normal", "linear"}, {"kn_N_m", 1e5}, {"damping_ratio", 0.3}})),
               testdem::settings(0));
  dem::Wall f = testdem::floor_plane();
  f.motion.velocity_m_s = Eigen::Vector3d(0, 0, 0.5);
  w.add_wall(f);
  w.add_body(
      dem::sphere_body({{Eigen::Vector3d::Zero(), 0.01}}, 2610, Eigen::Vector3d(0, 0, 0.0099)));
  EXPECT_NO_THROW(w.run_until(0.2));
  EXPECT_GT(w.bodies()[0].v.z(), 0.4);
}

// A pour whose first wave finds no room runs a world with walls and no bodies yet: its time
// must still advance (a zero step once made run_until wait forever).
TEST(SolverErrors, AWorldWithoutBodiesStillAdvancesInTime) {
  dem::World w(
      dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"}, {"kn_N_m", 1e5}})),
      testdem::settings(0));
  w.add_wall(testdem::floor_plane());
  w.run_until(0.01);
  EXPECT_NEAR(w.time_s(), 0.01, w.dt_s());
  EXPECT_GT(w.dt_s(), 0);
}

// A wall contact's shear spring is found by sphere, wall and triangle packed in 64 bits (12 for
// the wall, 20 for the triangle); beyond those counts two contacts would share one spring.
TEST(SolverErrors, MoreWallsOrWallTrianglesThanContactKeysHoldAreRefused) {
  dem::World w(
      dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"}, {"kn_N_m", 1e5}})),
      testdem::settings(1e-6));
  dem::Wall big;
  big.kind = dem::Wall::Kind::triangles;
  // (Each with an area: a triangle without one is left out of a wall.)
  const std::array<Eigen::Vector3d, 3> one = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                              Eigen::Vector3d(0, 1, 0)};
  big.triangles.resize((size_t(1) << 20) + 1, one);
  try {
    w.add_wall(big);
    FAIL() << "a wall of 2^20 + 1 triangles was accepted";
  } catch (const dem::DemError& e) {
    EXPECT_EQ(std::string(e.what()), "a triangle wall has 1048577 triangles, more than 1048576");
    EXPECT_NE(e.hint().find("decimate"), std::string::npos);
  }
  big.triangles.resize(size_t(1) << 20, one);
  EXPECT_EQ(w.add_wall(big), 0);  // exactly 2^20 fit
  dem::Wall plane;
  for (int k = 1; k < 4096; ++k) ASSERT_EQ(w.add_wall(plane), k);
  try {
    w.add_wall(plane);
    FAIL() << "a 4097th wall was accepted";
  } catch (const dem::DemError& e) {
    EXPECT_EQ(std::string(e.what()), "more than 4096 walls");
  }
}

// A triangle whose corners are on one line has no face and no normal (Ericson's closest point
// divides by its area): it is left out of a wall, and a wall of nothing else is refused.
TEST(SolverErrors, ATriangleWithoutAreaIsLeftOutOfAWallAndAWallOfNothingElseIsRefused) {
  dem::World w(
      dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"}, {"kn_N_m", 1e5}})),
      testdem::settings(1e-6));
  dem::Wall mesh;
  mesh.kind = dem::Wall::Kind::triangles;
  const std::array<Eigen::Vector3d, 3> flat = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                               Eigen::Vector3d(2, 0, 0)},
                                       face = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                               Eigen::Vector3d(0, 1, 0)};
  mesh.triangles = {flat, face, flat};
  ASSERT_EQ(w.add_wall(mesh), 0);
  ASSERT_EQ(w.walls()[0].triangles.size(), 1u);
  EXPECT_EQ(w.walls()[0].triangles[0][2], face[2]);
  mesh.triangles = {flat};
  EXPECT_THROW(w.add_wall(mesh), dem::DemError);
}
