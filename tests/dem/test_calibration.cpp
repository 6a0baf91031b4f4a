// Calibration and diagnosis (dem/calibrate.h, dem/diagnose.h, docs/calibration.md). The
// surrogate against closed forms; the measured-data file; calibration recovering a known truth;
// and the hidden-effect tests: measured data made by the virtual lab from the baseline model plus
// one hidden change at values drawn from a seed, diagnosed without being told.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "calibration/calibration_util.h"
#include "calibration_jobs.h"
#include "clumplib/library_io.h"
#include "dem/calibrate.h"
#include "dem/dem_error.h"
#include "dem/diagnose.h"
#include "measured_io.h"
#include "support/rock_library.h"
#include "support/run.h"

namespace {

const clumplib::Library& library() {
  static const clumplib::Library lib = testshapes::default_rock_library(
      std::string(ROCKCLUMP_TEST_CACHE_DIR) + "/calibration_library.json", "10");
  return lib;
}

dem::LabRun fake_run(double rho, double mu, double bulk, double angle, int seeds = 1) {
  dem::LabRun r;
  r.micro.particle_density_kg_m3 = rho;
  r.micro.friction = mu;
  r.lab.value["fill.bulk_density_kg_m3"] = bulk;
  r.lab.value["repose.angle_deg"] = angle;
  r.lab.seeds = seeds;
  return r;
}

}  // namespace

// Bulk density proportional to particle density is a straight line of slope 1 in log-log; an
// angle linear in log(friction) likewise: the surrogate must recover both exactly, predict
// between the runs, and know that a prediction at the runs' centre averages all of them.
TEST(Surrogate, RecoversPowerLawsExactlyAndItsLeverageAtTheCentreIsOneOverTheRuns) {
  std::vector<dem::LabRun> runs;
  const double rhos[] = {1500, 2000, 2600, 2000}, mus[] = {0.5, 0.5, 0.7, 0.9};
  for (int i = 0; i < 4; ++i)
    runs.push_back(fake_run(rhos[i], mus[i], 0.52 * rhos[i] * std::pow(mus[i], -0.1),
                            30 + 12 * std::log(mus[i])));
  const std::vector<dem::FreeParameter> p = {dem::free_parameter("particle_density_kg_m3"),
                                             dem::free_parameter("friction")};
  const auto s =
      dem::Surrogate::fit(runs, p, {"fill.bulk_density_kg_m3", "repose.angle_deg"}, nullptr);
  dem::Microproperties m;
  m.particle_density_kg_m3 = 2300;
  m.friction = 0.62;
  EXPECT_NEAR(s.predict("fill.bulk_density_kg_m3", m), 0.52 * 2300 * std::pow(0.62, -0.1), 1e-6);
  EXPECT_NEAR(s.predict("repose.angle_deg", m), 30 + 12 * std::log(0.62), 1e-9);
  EXPECT_NEAR(s.slope("fill.bulk_density_kg_m3", "particle_density_kg_m3"), 1.0, 1e-9);
  // At the centroid of the runs' coordinates the leverage is 1/n.
  double lr = 0, lm = 0;
  for (const auto& r : runs)
    lr += std::log(r.micro.particle_density_kg_m3) / 4, lm += std::log(r.micro.friction) / 4;
  m.particle_density_kg_m3 = std::exp(lr);
  m.friction = std::exp(lm);
  EXPECT_NEAR(s.leverage("repose.angle_deg", m), 0.25, 1e-9);
  // A run of three seeds weighs three: the leverage at its point falls accordingly.
  runs.push_back(fake_run(2000, 0.7, 1000, 33, 3));
  const auto s3 = dem::Surrogate::fit(runs, p, {"repose.angle_deg"}, nullptr);
  m.particle_density_kg_m3 = 2000;
  m.friction = 0.7;
  EXPECT_LT(s3.leverage("repose.angle_deg", m), 1.0 / 3 + 1e-9);
}

// An extension's family (another mass model) borrows the baseline's slopes: with one run of its
// own the surrogate is that run shifted along the known slopes.
TEST(Surrogate, AFamilyWithOneRunBorrowsTheBaselinesSlopes) {
  std::vector<dem::LabRun> base = {fake_run(1500, 0.5, 800, 25), fake_run(2000, 0.5, 1066.7, 25),
                                   fake_run(1500, 0.8, 800, 31)};
  const std::vector<dem::FreeParameter> p = {dem::free_parameter("particle_density_kg_m3"),
                                             dem::free_parameter("friction")};
  const std::vector<std::string> keys = {"fill.bulk_density_kg_m3", "repose.angle_deg"};
  const auto known = dem::Surrogate::fit(base, p, keys, nullptr);
  std::vector<dem::LabRun> own = {fake_run(2610, 0.6, 1200, 30)};
  own[0].micro.mass_model = "mesh";
  const auto s = dem::Surrogate::fit(own, p, keys, &known);
  dem::Microproperties m = own[0].micro;
  m.friction = 0.6 * 1.6;
  EXPECT_NEAR(s.predict("repose.angle_deg", m), 30 + 6.0 / std::log(1.6) * std::log(1.6), 1e-6);
  EXPECT_NEAR(s.leverage("repose.angle_deg", own[0].micro), 1.0, 1e-9);
}

// The roll-off's onset angle rises about 5 deg from mu_r 0 to 0.3 and then stays (a scan of
// the calibration library, docs/calibration.md). Runs at 0 (the baseline's), the design's step to
// 0.3 and an optimum at 0.6: the straight line through them, pinned by the many runs at 0,
// misses the knee and the plateau by more than a seed's noise; the surrogate's bend along mu_r,
// when asked for, follows the runs there. A response that is straight gets next to no bend: its
// residuals are noise.
TEST(Surrogate, WithTheBendAResponseThatSaturatesAlongTheRollingCoefficientIsFollowedNearItsRuns) {
  const std::string key = "roll-off.angle_deg";
  auto angle = [](double mu) { return 36 + 5 * std::min(mu / 0.3, 1.0); };
  const double mus[] = {0, 0, 0, 0, 0, 0, 0, 0, 0.3, 0.6};
  const double scatter[] = {0.4, -0.6, 0.2, -0.1, 0.5, -0.3, 0.1, -0.2, 0.3, -0.3};
  std::vector<dem::LabRun> bent, straight;
  for (int i = 0; i < 10; ++i) {
    dem::LabRun r;
    r.micro.rolling_friction = mus[i];
    r.lab.value[key] = angle(mus[i]) + scatter[i];
    bent.push_back(r);
    r.lab.value[key] = 36 + 10 * mus[i] + scatter[i];
    straight.push_back(r);
  }
  const std::vector<dem::FreeParameter> p = {dem::free_parameter("rolling_friction")};
  const dem::SeedNoise noise = {{key, 0.5}};
  const auto line = dem::Surrogate::fit(bent, p, {key}, nullptr);  // no noise known: a line
  const auto s = dem::Surrogate::fit(bent, p, {key}, nullptr, &noise, true);
  dem::Microproperties m;
  m.rolling_friction = 0.3;
  EXPECT_GT(angle(0.3) - line.predict(key, m), 1.5);  // below the knee
  EXPECT_NEAR(s.predict(key, m), angle(0.3), 0.3);
  m.rolling_friction = 0.6;
  EXPECT_GT(line.predict(key, m) - angle(0.6), 0.5);  // above the plateau
  EXPECT_NEAR(s.predict(key, m), angle(0.6), 0.3);
  m.rolling_friction = 0;
  EXPECT_NEAR(s.predict(key, m), angle(0), 0.25);
  // Without asking for the bend, the surrogate is the straight line.
  const auto off = dem::Surrogate::fit(bent, p, {key}, nullptr, &noise);
  m.rolling_friction = 0.3;
  EXPECT_GT(angle(0.3) - off.predict(key, m), 1.5);
  const auto line_s = dem::Surrogate::fit(straight, p, {key}, nullptr);
  const auto bend_s = dem::Surrogate::fit(straight, p, {key}, nullptr, &noise, true);
  for (double mu : {0.0, 0.3, 0.6}) {
    m.rolling_friction = mu;
    EXPECT_NEAR(bend_s.predict(key, m), line_s.predict(key, m), 0.1) << mu;
  }
}

// One step along kn in which the bulk stiffness fell, by less than its seed noise: Bayes's rule
// weighs the runs' slope against the physical prior's (0.8 +- 0.3 per e-fold) by their
// information, S_xx / noise^2 against 1 / sd^2, and the posterior rises as the prior does.
// Without a noise the runs alone speak.
TEST(Surrogate, APhysicalPriorWeighsANoisySlopeAgainstItselfAsBayesRuleDoes) {
  std::vector<dem::LabRun> runs(2);
  const double kn[] = {1e6, 1.6e6}, k_bulk[] = {1.0e6, 0.9e6};
  for (int i = 0; i < 2; ++i) {
    runs[i].micro.kn_N_m = kn[i];
    runs[i].lab.value["compression.bulk_stiffness_full_size_N_m"] = k_bulk[i];
  }
  const std::vector<dem::FreeParameter> p = {dem::free_parameter("kn_N_m")};
  const std::vector<std::string> keys = {"compression.bulk_stiffness_full_size_N_m"};
  double b0, sd;
  ASSERT_TRUE(dem::slope_prior(keys[0], "kn_N_m", b0, sd));
  EXPECT_EQ(b0, 0.8);
  const double data = std::log(0.9) / std::log(1.6);  // the runs' slope: falling
  EXPECT_NEAR(dem::Surrogate::fit(runs, p, keys, nullptr).slope(keys[0], "kn_N_m"), data, 1e-12);
  // One seed's noise: 30 % of the mean stiffness, in log units 0.3.
  const dem::SeedNoise noise = {{keys[0], 0.3 * 0.95e6}};
  const double sxx = 2 * std::pow(0.5 * std::log(1.6), 2), lambda = 0.3 * 0.3 / (sd * sd);
  const double posterior = (sxx * data + lambda * b0) / (sxx + lambda);
  const auto s = dem::Surrogate::fit(runs, p, keys, nullptr, &noise);
  EXPECT_NEAR(s.slope(keys[0], "kn_N_m"), posterior, 1e-9);
  EXPECT_GT(posterior, 0.3);
  // Friction shapes the packing: how the angle of repose moves with it is the runs' to say.
  EXPECT_FALSE(dem::slope_prior("repose.angle_deg", "friction", b0, sd));
  EXPECT_FALSE(dem::slope_prior("repose.angle_deg", "wall_friction", b0, sd));
  // The roll-off rig lets only shape and rolling resistance act: every other slope is zero.
  for (const char* key :
       {"roll-off.angle_deg", "roll-off.runout_time_s", "roll-off.drop_travel_m"}) {
    for (const char* p : {"friction", "wall_friction", "kn_N_m", "particle_density_kg_m3"}) {
      ASSERT_TRUE(dem::slope_prior(key, p, b0, sd)) << key << " " << p;
      EXPECT_EQ(b0, 0) << key << " " << p;
    }
    EXPECT_FALSE(dem::slope_prior(key, "rolling_friction", b0, sd)) << key;
  }
  // Between platens: the stiffness goes as kn, the curve's shape with no scale.
  ASSERT_TRUE(dem::slope_prior("platen.stiffness_N_m", "kn_N_m", b0, sd));
  EXPECT_EQ(b0, 1);
  ASSERT_TRUE(dem::slope_prior("platen.stiffening", "youngs_modulus_Pa", b0, sd));
  EXPECT_EQ(b0, 0);
}

// The main job hands the calibration's lab runs to the diagnosis through calibration.json.
// A surrogate is a function of its model's free microproperties, everything else held: a run
// that differs in one the model holds fixed (a rolling extension's mu_r, a sweep's damping) is
// not a sample of it, whatever its family; the stiffness that does not act (E for a linear
// contact) does not count.
TEST(Surrogate, ARunThatDiffersInAMicropropertyTheModelHoldsIsNotOneOfItsSamples) {
  dem::Microproperties model;
  const std::vector<std::string> free = {"particle_density_kg_m3", "friction", "kn_N_m"};
  dem::Microproperties run = model;
  run.friction = 0.9, run.kn_N_m *= 2, run.particle_density_kg_m3 = 1610;
  EXPECT_TRUE(dem::same_model(run, model, free));
  run.youngs_modulus_Pa *= 3;  // does not act in a linear contact
  EXPECT_TRUE(dem::same_model(run, model, free));
  for (const char* held : {"rolling_friction", "damping_ratio", "wall_friction"}) {
    dem::Microproperties other = model;
    other.set(held, other.get(held) + 0.1);
    EXPECT_FALSE(dem::same_model(other, model, free)) << held;
    std::vector<std::string> with = free;
    with.push_back(held);
    EXPECT_TRUE(dem::same_model(other, model, with)) << held;
  }
  dem::Microproperties mesh = model;
  mesh.mass_model = "mesh";
  EXPECT_FALSE(dem::same_model(mesh, model, free));
}

TEST(LabRuns, JsonRoundTripKeepsEveryMicropropertyModelChoiceAndResponse) {
  dem::LabRun r;
  r.micro.mass_model = "mesh";
  r.micro.normal = "hertz_mindlin";
  r.micro.spheres_per_clump = 35;
  r.micro.poisson_ratio = 0.21;
  double v = 1.5;
  for (const auto& n : dem::microproperty_names()) r.micro.set(n, v *= 1.7);
  r.lab.value = {{"fill.bulk_density_kg_m3", 1357.25}, {"repose.angle_deg", 33.125}};
  r.lab.spread = {{"fill.bulk_density_kg_m3", 12.5}, {"repose.angle_deg", 1.75}};
  r.lab.seeds = 3;
  const auto back = rockclump_cli::lab_runs_from_json(
      nlohmann::json::parse(rockclump_cli::lab_runs_json({r, r}).dump()));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].micro.mass_model, "mesh");
  EXPECT_EQ(back[1].micro.normal, "hertz_mindlin");
  EXPECT_EQ(back[1].micro.spheres_per_clump, 35);
  EXPECT_EQ(back[1].micro.poisson_ratio, 0.21);
  for (const auto& n : dem::microproperty_names()) EXPECT_EQ(back[1].micro.get(n), r.micro.get(n));
  EXPECT_EQ(back[1].lab.value, r.lab.value);
  EXPECT_EQ(back[1].lab.spread, r.lab.spread);
  EXPECT_EQ(back[1].lab.seeds, 3);
  EXPECT_THROW(rockclump_cli::lab_runs_from_json(nlohmann::json::parse(R"([{"micro": {}}])")),
               dem::DemError);
}

TEST(MeasuredFile, TheStudysDataReadsWithItsSixMeasuredValues) {
  const auto d = rockclump_cli::read_measured(std::string(ROCKCLUMP_SOURCE_DIR) +
                                              "/scans/study/measured.json");
  ASSERT_NE(d.find("material.particle_density_kg_m3"), nullptr);
  EXPECT_EQ(d.find("material.particle_density_kg_m3")->value, 2610);
  EXPECT_EQ(d.find("fill.bulk_density_kg_m3")->value, 1357);
  EXPECT_EQ(d.find("fill.porosity")->value, 0.48);
  EXPECT_EQ(d.find("repose.angle_deg")->value, 36.0);
  EXPECT_EQ(d.find("compression.bulk_stiffness_full_size_N_m")->value, 1.44e6);
  EXPECT_EQ(d.find("wall-friction.friction_coefficient")->value, 0.62);
  EXPECT_EQ(d.responses.size(), 6u);
}

TEST(MeasuredFile, BadFilesAreRefusedNamingThePlace) {
  const std::string dir = std::string(ROCKCLUMP_TEST_CACHE_DIR) + "/measured_bad";
  std::filesystem::create_directories(dir);
  const std::pair<const char*, const char*> cases[] = {
      {R"({"format": "rockclump-library", "version": 1})", "/format"},
      {R"({"format": "rockclump-measured", "version": 2})", "/version"},
      {R"({"format": "rockclump-measured", "version": 1, "tests": {"fill": {"porosty": {"value": 0.4, "uncertainty": 0.01}}}})",
       "/tests/fill/porosty"},
      {R"({"format": "rockclump-measured", "version": 1, "tests": {"fill": {"porosity": {"value": 0.4, "uncertainty": 0}}}})",
       "/tests/fill/porosity/uncertainty"},
      {R"({"format": "rockclump-measured", "version": 1, "tests": {"fill": {"porosity": {"value": 0.4}}}})",
       "/tests/fill/porosity"},
      {R"({"format": "rockclump-measured", "version": 1, "tests": {"drum": {}}})", "/tests/drum"},
      {R"({"format": "rockclump-measured", "version": 1, "material": {"particle_density_kg_m3": {"value": -5, "uncertainty": 1}}})",
       "/material/particle_density_kg_m3"},
      {R"({"format": "rockclump-measured", "version": 1})", "no measured response"},
      {R"({"format": "rockclump-measured", "version": 1, "material": {"particle_density_kg_m3": {"value": 2610, "uncertainty": 26}}})",
       "/tests: holds no lab test's response"},
      {R"({"format": "rockclump-measured", "version": 1, "tests": {"compression": {"curves": {"load_displacement": {"columns": ["a", "b"], "rows": [[1]]}}}}})",
       "/rows/0"},
  };
  int i = 0;
  for (const auto& [text, where] : cases) {
    const std::string f = dir + "/bad_" + std::to_string(i++) + ".json";
    std::ofstream(f) << text;
    try {
      rockclump_cli::read_measured(f);
      ADD_FAILURE() << "accepted " << text;
    } catch (const dem::DemError& e) {
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  }
}

namespace {

// The virtual lab's size for these tests: small enough for the suite, large enough that the
// effects stand above the seed-to-seed noise (docs/calibration.md; bench/ has larger runs).
constexpr int kParticles = 40;

dem::LabOptions lab(uint64_t seed) {
  dem::LabOptions o;
  o.particles = kParticles;
  o.seeds = 1;
  o.seed = seed;
  o.jobs = 2;
  return o;
}

std::string describe(const dem::Diagnosis& d) {
  std::string s =
      "cause " + d.cause + ", best " + d.best + ", gain " + std::to_string(d.score_gain) + "\n";
  s += "  baseline score " + std::to_string(d.baseline.score) + "\n";
  for (const auto& c : d.candidates)
    s += "  " + c.name + " score " + std::to_string(c.score) + "\n";
  for (const auto& f : d.findings)
    s += "  " + f.measured.key() + ": measured " + std::to_string(f.measured.value) + " initial " +
         std::to_string(f.initial) + " baseline " + std::to_string(f.baseline) + " (z " +
         std::to_string(f.baseline_z) + ") extended " + std::to_string(f.extended) + " (z " +
         std::to_string(f.extended_z) + "), errors " + std::to_string(f.baseline_error_pct) +
         " -> " + std::to_string(f.extended_error_pct) + " %, noise " +
         std::to_string(f.noise_pct) + " %\n";
  s += "  held-out chi2 " + std::to_string(d.heldout_chi2_baseline) + " -> " +
       std::to_string(d.heldout_chi2_extended) + " over " + std::to_string(d.heldout_count) + "\n";
  for (const auto& p : d.patterns) s += "  - " + p + "\n";
  return s;
}

}  // namespace

// A lab whose bulk stiffness is proportional to kn^0.8 and whose runs blow up below kn = 8e5 N/m
// (as a soft contact under a heavy clump overlaps too far at the pour's impact), asked for a
// stiffness that needs kn near 4.4e5: the optimum's run fails, the calibration tries again
// halfway back towards its start (in log kn: near 8.7e5, which runs) and says so, instead of
// ending; its result is the verified point that fits best, never behind the start. The lab is
// the recall hook alone: no clump is simulated.
TEST(Calibrate, AnOptimumWhoseRunBlowsUpIsTriedHalfwayBackAndTheFitEndsNoWorseThanItsStart) {
  const std::string key = "compression.bulk_stiffness_full_size_N_m";
  auto stiffness = [](double kn) { return 1e6 * std::pow(kn / 1.72e6, 0.8); };
  dem::MeasuredData d;
  d.responses.push_back({"compression", "bulk_stiffness_full_size_N_m", stiffness(4.4e5), 2e4});
  dem::CalibrationOptions o;
  o.lab.recall = [&](const dem::Microproperties& m, const std::vector<std::string>&,
                     const dem::LabOptions&, dem::LabResult& out) {
    if (m.kn_N_m < 8e5)
      throw dem::DemError("overlap of 60 % of a sphere's radius between body 3 and wall 'floor'");
    out.value[key] = stiffness(m.kn_N_m);
    out.spread[key] = 0;
    return true;
  };
  const dem::Microproperties start;  // kn 1.72e6
  const auto c = dem::calibrate_joint(clumplib::Library{}, d, start,
                                      {dem::free_parameter("kn_N_m")}, {key}, o, {});
  std::string log;
  for (const std::string& l : c.log) log += l + "\n";
  EXPECT_NE(log.find("halfway back"), std::string::npos) << log;
  EXPECT_GE(c.final.kn_N_m, 8e5) << log;
  EXPECT_LT(c.final.kn_N_m, 0.75 * start.kn_N_m) << log;  // it moved towards the measured
  EXPECT_LT(std::abs(c.final_lab.value.at(key) - d.responses[0].value),
            std::abs(stiffness(start.kn_N_m) - d.responses[0].value));
}

// Each microproperty is calibrated against the response it mostly sets when the data hold it,
// and held at its start when not: a lab that measured only the tilt test calibrates the wall
// friction alone (such data were refused, after minutes of full-size fills, for lacking a bulk
// density). Data holding none of the four are refused.
TEST(Calibrate, AMicropropertyWhoseResponseIsNotMeasuredIsHeldAtItsStart) {
  const std::vector<std::string> free = {"particle_density_kg_m3", "friction", "wall_friction",
                                         "kn_N_m"};
  dem::MeasuredData d;
  d.responses.push_back({"material", "particle_density_kg_m3", 2610, 26});
  d.responses.push_back({"wall-friction", "friction_coefficient", 0.62, 0.02});
  const auto order = dem::calibration_order(free, d);
  ASSERT_EQ(order.size(), 1u);
  EXPECT_EQ(order[0].first, "wall_friction");
  EXPECT_EQ(order[0].second, "wall-friction.friction_coefficient");
  d.responses.push_back({"repose", "angle_deg", 36, 1});
  EXPECT_EQ(dem::calibration_order(free, d).size(), 2u);
  d.responses = {{"material", "particle_density_kg_m3", 2610, 26}};
  EXPECT_THROW(dem::calibration_order(free, d), dem::DemError);
}

// The study's procedure recovers a known truth: the virtual lab measures bulk density and wall
// friction for particle density 2000 kg/m3 and wall friction 0.45; one pass of sweeps from the
// study's start (2610 measured, 0.62) lands within the noise of both, and the joint
// calibration on the sweep runs agrees.
TEST(Calibrate, TheStudysSweepsAndTheJointFitRecoverAKnownDensityAndWallFriction) {
  dem::Microproperties truth;
  truth.mass_model = "mesh";
  truth.particle_density_kg_m3 = 2000;
  truth.wall_friction = 0.45;
  truth.kn_N_m = 1e6;
  const std::vector<std::string> keys = {"fill.bulk_density_kg_m3",
                                         "wall-friction.friction_coefficient"};
  dem::LabOptions m = lab(1001);
  m.seeds = 2;
  const dem::MeasuredData d = dem::measure(library(), truth, keys, m, 0, 1);
  dem::Microproperties start = truth;
  start.particle_density_kg_m3 = 2610;
  start.wall_friction = 0.62;
  dem::CalibrationOptions o;
  o.lab = lab(1);
  o.max_rounds = 1;
  const auto step =
      dem::calibrate_stepwise(library(), d, start,
                              {{"particle_density_kg_m3", "fill.bulk_density_kg_m3"},
                               {"wall_friction", "wall-friction.friction_coefficient"}},
                              o);
  // Within two standard uncertainties: the fill at 40 clumps scatters by about 6 % a seed, so a
  // density calibrated on single-seed runs against a two-seed measurement is known to about 7 %
  // (the start, 2610, is 30 % off).
  constexpr double kDensityTolerance = 0.15 * 2000;
  EXPECT_NEAR(step.final.wall_friction, 0.45, 0.03);
  EXPECT_NEAR(step.final.particle_density_kg_m3, 2000, kDensityTolerance);
  ASSERT_EQ(step.microproperties.size(), 2u);
  EXPECT_EQ(step.microproperties[0].initial, 2610);
  const auto joint = dem::calibrate_joint(
      library(), d, step.final,
      {dem::free_parameter("particle_density_kg_m3"), dem::free_parameter("wall_friction")}, keys,
      o, step.runs);
  EXPECT_NEAR(joint.final.wall_friction, 0.45, 0.03);
  EXPECT_NEAR(joint.final.particle_density_kg_m3, 2000, kDensityTolerance);
}

// The repose test starts from the bulk density test's full box, so a lab run needing both
// fills the box once: its bulk density, porosity and their seed spread must be those of the
// fill test run alone, to the last bit (the same seed pours the same box).
namespace {
// The `mesh` mass model at kn 1e6 N/m, and a lab of 20 clumps per test on two jobs.
dem::Microproperties mesh_micro() {
  dem::Microproperties m;
  m.mass_model = "mesh";
  m.kn_N_m = 1e6;
  return m;
}
dem::LabOptions small_lab(int seeds) {
  dem::LabOptions o;
  o.particles = 20;
  o.seeds = seeds;
  o.jobs = 2;
  return o;
}
}  // namespace

TEST(LabRuns, ALabWithReposeTakesTheBulkDensityFromTheReposeBoxExactly) {
  const dem::Microproperties m = mesh_micro();
  const dem::LabOptions o = small_lab(2);
  const std::vector<std::string> fill = {"fill.bulk_density_kg_m3", "fill.porosity"};
  const dem::LabResult alone = dem::run_lab(library(), m, fill, o);
  const dem::LabResult both = dem::run_lab(
      library(), m, {"fill.bulk_density_kg_m3", "fill.porosity", "repose.angle_deg"}, o);
  for (const std::string& k : fill) {
    EXPECT_EQ(alone.value.at(k), both.value.at(k)) << k;
    EXPECT_EQ(alone.spread.at(k), both.spread.at(k)) << k;
    EXPECT_GT(alone.spread.at(k), 0) << k;  // two seeds, two packings
  }
  EXPECT_TRUE(both.value.count("repose.angle_deg"));
  int fill_curves = 0;
  for (const auto& [experiment, curve] : both.curves)
    fill_curves += experiment == "fill" && curve.name == "density_profile";
  EXPECT_EQ(fill_curves, 1);
}

// A smaller box packs looser: the layer along its walls, where clumps pack badly, is a larger
// share of it. The correction is the ratio of the two boxes' bulk densities; the lab then reports
// its own bulk density times it, and its solid fraction (1 - porosity) times it too. Equal sizes
// need no correction and run nothing.
TEST(LabRuns, ASmallerBoxPacksLooserAndTheSizeCorrectionScalesItsBulkDensityAndSolidFraction) {
  const dem::Microproperties m = mesh_micro();
  dem::LabOptions o = small_lab(1);
  const dem::SizeCorrection same = dem::size_correction(library(), m, 20, o);
  EXPECT_EQ(same.factor, 1);
  EXPECT_EQ(same.wall_s, 0);
  const dem::SizeCorrection c = dem::size_correction(library(), m, 80, o);
  EXPECT_EQ(c.lab_seeds, 12);  // 3 x 80 / 20, at most 12
  EXPECT_GT(c.measured_size_kg_m3, c.lab_size_kg_m3);
  EXPECT_NEAR(c.factor, c.measured_size_kg_m3 / c.lab_size_kg_m3, 1e-12);
  EXPECT_LT(c.factor, 1.3);
  const std::vector<std::string> fill = {"fill.bulk_density_kg_m3", "fill.porosity"};
  const dem::LabResult raw = dem::run_lab(library(), m, fill, o);
  o.bulk_density_factor = c.factor;
  const dem::LabResult corrected = dem::run_lab(library(), m, fill, o);
  EXPECT_NEAR(corrected.value.at(fill[0]), raw.value.at(fill[0]) * c.factor, 1e-9);
  EXPECT_NEAR(1 - corrected.value.at(fill[1]), (1 - raw.value.at(fill[1])) * c.factor, 1e-12);
}

// The hidden-effect tests: the truth is the baseline model (uncorrected mass, linear contact,
// no rolling resistance) at microproperties drawn from a seed, plus one hidden change; the
// virtual lab measures it with insertion seeds diagnose never uses.
namespace {

dem::Microproperties hidden_truth(const std::string& change, uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  dem::Microproperties m;
  m.mass_model = "uncorrected";
  m.particle_density_kg_m3 = U(2400, 2800);
  m.friction = U(0.55, 0.8);
  m.kn_N_m = std::exp(U(std::log(6e5), std::log(2e6)));
  m.damping_ratio = 0.05;
  m.wall_friction = U(0.5, 0.7);
  if (change == "overlap_mass") m.mass_model = "mesh";
  if (change == "hertz_mindlin") {
    m.normal = "hertz_mindlin";
    m.youngs_modulus_Pa = std::exp(U(std::log(3e9), std::log(1e10)));
  }
  if (change == "rolling_resistance") m.rolling_friction = U(0.35, 0.6);
  return m;
}

dem::Diagnosis diagnose_hidden(const std::string& change, uint64_t seed) {
  const dem::Microproperties truth = hidden_truth(change, seed);
  dem::LabOptions m = lab(1001);
  m.seeds = 3;
  std::vector<std::string> keys;
  for (const auto& k : dem::measurable_responses())
    if (k.rfind("hopper.", 0) != 0 && k != "roll-off.rolled_fraction") keys.push_back(k);
  const dem::MeasuredData d = dem::measure(library(), truth, keys, m, 0, 1);
  dem::DiagnoseOptions o;
  o.lab = lab(1);
  o.noise_seeds = 3;
  const dem::Diagnosis out = dem::diagnose(library(), d, o);
  std::printf("hidden %s (seed %llu):\n%s\n", change.c_str(), (unsigned long long)seed,
              describe(out).c_str());
  return out;
}

// A diagnosis at 40 clumps takes about 20 lab runs, about 3 minutes on two cores alone
// (docs/calibration.md has the runs): the HiddenEffect tests are labelled `long`, and
// QUICK=1 tools/bootstrap test leaves them out; bench/bench_diagnose.sh runs larger versions. The
// Hertzian truth is found by the platen test (the bed's compression curve scatters too much at
// this size), the rolling resistance by the roll-off test.

// The held-out gain on one response: the error falls by more than its noise band.
void expect_heldout_gain(const dem::Diagnosis& d, const std::string& key) {
  for (const auto& f : d.findings)
    if (f.measured.key() == key) {
      EXPECT_FALSE(f.fitted_baseline) << key;
      EXPECT_GT(std::abs(f.baseline_error_pct) - std::abs(f.extended_error_pct), f.noise_pct)
          << key << "\n"
          << describe(d);
      return;
    }
  ADD_FAILURE() << "no finding for " << key;
}

}  // namespace

TEST(HiddenEffect, WithNoHiddenChangeNothingBeatsTheBaseline) {
  const auto d = diagnose_hidden("none", 11);
  EXPECT_EQ(d.cause, "none") << describe(d);
}

TEST(HiddenEffect, AClumpMassFromTheMeshIsFoundAsOverlapMass) {
  const auto d = diagnose_hidden("overlap_mass", 12);
  EXPECT_EQ(d.cause, "overlap_mass") << describe(d);
  expect_heldout_gain(d, "material.particle_density_kg_m3");
}

TEST(HiddenEffect, HertzianContactsAreFoundByTheLoadCurveOfSingleClumpsBetweenPlatens) {
  const auto d = diagnose_hidden("hertz_mindlin", 13);
  EXPECT_EQ(d.cause, "hertz_mindlin") << describe(d);
  expect_heldout_gain(d, "platen.stiffening");
}

TEST(HiddenEffect, RollingResistanceIsFoundByTheRollOffTest) {
  const auto d = diagnose_hidden("rolling_resistance", 14);
  EXPECT_EQ(d.cause, "rolling_resistance") << describe(d);
  // The run-out (how long a started clump takes to roll two sizes on) calibrates mu_r, so it is
  // not held out from the extension; the roll-off's other two results are (the tilt at which a
  // clump starts, and how far a dropped one goes), and the mu_r fitted to the run-out predicts
  // them.
  expect_heldout_gain(d, "roll-off.angle_deg");
  expect_heldout_gain(d, "roll-off.drop_travel_m");
  EXPECT_LT(d.heldout_chi2_extended, d.heldout_chi2_baseline) << describe(d);
}

// What the study found (FACTS.md): with the measured particle density the uncorrected clumps
// make the bulk far too dense (56 % in the study); correcting the clump mass fixes it so that
// 2610 kg/m3 can be used instead of a calibrated 1610. Run through the CLI, whose JSON is checked.
// In the default suite (about 9 minutes on two cores, the size correction's full box included).
TEST(Diagnose, OnTheStudysDataTheCauseIsOverlapMassAndTheMeasuredDensityCanBeUsed) {
  library();
  const std::string lib = std::string(ROCKCLUMP_TEST_CACHE_DIR) + "/calibration_library.json";
  const std::string out = std::string(ROCKCLUMP_TEST_CACHE_DIR) + "/study_diagnosis.json";
  const auto r = testshapes::run_rockclump(
      "diagnose --measured '" + std::string(ROCKCLUMP_SOURCE_DIR) +
      "/scans/study/measured.json' --library '" + lib + "' --particles " +
      std::to_string(kParticles) + " --noise-seeds 2 --json -o '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cause"], "overlap_mass") << j.dump(1);
  // The study's data are full size, the lab's box holds 40 clumps: the lab's bulk density is
  // corrected by the ratio of the two boxes' (a reduced box packs looser).
  ASSERT_TRUE(j.contains("size_correction"));
  EXPECT_TRUE(j["size_correction"]["applied"].get<bool>());
  EXPECT_GT(j["size_correction"]["factor"].get<double>(), 1.03);
  ASSERT_TRUE(j.contains("gain") && j.contains("findings"));
  EXPECT_GT(j["gain"]["score"].get<double>(), 10);
  bool bulk = false;
  for (const auto& f : j["findings"])
    if (f["response"] == "fill.bulk_density_kg_m3") {
      bulk = true;
      EXPECT_GT(f["initial_error_pct"].get<double>(), 25) << j.dump(1);  // the study: +56 %
      EXPECT_LT(std::abs(f["extended_error_pct"].get<double>()), 10) << j.dump(1);
    }
  EXPECT_TRUE(bulk);
  // The baseline matches the bulk density only with a particle density far below the measured;
  // the extension uses the measured one.
  EXPECT_LT(j["baseline"]["properties"]["particle_density_kg_m3"].get<double>(), 0.8 * 2610);
  for (const auto& c : j["candidates"])
    if (c["name"] == "overlap_mass") {
      EXPECT_EQ(c["properties"]["particle_density_kg_m3"].get<double>(), 2610);
    }
  // The study's tests cannot tell rolling resistance from friction: the output says so.
  bool said = false;
  for (const auto& n : j["notes"])
    said = said || n.get<std::string>().find("roll-off") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(CalibrationCli, BadInputGetsOneErrorLineAndExitTwo) {
  const std::string lib = std::string(ROCKCLUMP_TEST_CACHE_DIR) + "/calibration_library.json";
  library();
  const std::string dir = std::string(ROCKCLUMP_TEST_CACHE_DIR) + "/calibration_cli";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/bad.json")
      << R"({"format": "rockclump-measured", "version": 1, "tests": {"fill": {"porosity": 0.4}}})";
  std::ofstream(dir + "/ks.json")
      << R"({"particle_density_kg_m3": 2610, "mass_model": "mesh", "spheres_per_clump": 10,
  "contact": {"normal": "linear", "kn_N_m": 1e6, "ks_N_m": 5e5, "friction": 0.5, "damping_ratio": 0.1},
  "wall": {"friction": 0.5}})";
  const std::string cases[] = {
      "diagnose --measured '" + dir + "/bad.json' --library '" + lib + "'",
      "calibrate --measured '" + dir + "/bad.json' --library '" + lib + "' -o '" + dir + "/p.json'",
      "measure --props '" + dir + "/ks.json' --library '" + lib + "' -o '" + dir + "/m.json'",
      "diagnose --measured '" + std::string(ROCKCLUMP_SOURCE_DIR) +
          "/scans/study/measured.json' --library '" + lib + "' --candidates drum",
  };
  for (const auto& c : cases) {
    const auto r = testshapes::run_rockclump(c);
    EXPECT_EQ(r.exit_code, 2) << c << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/p.json"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/m.json"));
}
