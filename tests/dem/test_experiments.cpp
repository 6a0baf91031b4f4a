// The study's lab tests at reduced size (dem/experiment.h): each asserts the physics the study
// found or the closed form a test must reproduce. The library (12 default rocks at 10, 35 and 75
// spheres) is built once into the build folder and reused.
#include "dem/experiment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "clumplib/library_io.h"
#include "dem/dem_error.h"
#include "json_params.h"
#include "support/rock_library.h"
#include "support/run.h"

namespace {

const clumplib::Library& library() {
  static const clumplib::Library lib = testshapes::default_rock_library(
      std::string(ROCKCLUMP_TEST_CACHE_DIR) + "/experiment_library.json", "10,35,75");
  return lib;
}

// The study's final calibrated properties (FACTS.md), with the measured particle density and
// the given overrides (dotted keys into the JSON).
dem::Properties props(const nlohmann::json& overrides = nlohmann::json::object()) {
  nlohmann::json j = {{"particle_density_kg_m3", 2610},
                      {"mass_model", "mesh"},
                      {"spheres_per_clump", 10},
                      {"contact",
                       {{"normal", "linear"},
                        {"kn_N_m", 6.2e5},
                        {"ks_N_m", 6.2e5},
                        {"friction", 0.9},
                        {"damping_ratio", 0.23},
                        {"rolling", {{"model", "none"}}}}},
                      {"wall", {{"friction", 0.85}}}};
  for (auto it = overrides.begin(); it != overrides.end(); ++it) {
    nlohmann::json* at = &j;
    std::string key = it.key();
    for (size_t dot; (dot = key.find('.')) != std::string::npos; key = key.substr(dot + 1))
      at = &(*at)[key.substr(0, dot)];
    (*at)[key] = it.value();
  }
  return dem::read_properties(rockclump_cli::json_to_params(j, "props.json"));
}

dem::ExperimentResult run(const std::string& name, const dem::Properties& p, int particles,
                          int seeds = 1) {
  dem::ExperimentOptions o;
  o.particles = particles;
  o.seeds = seeds;
  return dem::run_experiment(name, library(), p, o);
}

}  // namespace

TEST(Experiments, AFilledBoxHasTheBulkDensityAndPorosityOfPouredRockAndPacksLooserAtItsWalls) {
  const auto r = run("fill", props(), 60);
  EXPECT_GT(r.scalar("bulk_density_kg_m3"), 1000);
  EXPECT_LT(r.scalar("bulk_density_kg_m3"), 1700);
  EXPECT_GT(r.scalar("porosity"), 0.35);
  EXPECT_LT(r.scalar("porosity"), 0.60);
  EXPECT_LT(r.scalar("porosity_central"), r.scalar("porosity"));  // the wall effect
  EXPECT_GT(r.scalar("clumps_in_box"), 30);
}

TEST(Experiments, UncorrectedMassMakesBulkDensityGrowWithSpheresPerClumpButTheMeshModelDoesNot) {
  // The study's 10/35/75 finding (2117, 3229, 4291 kg/m3): overlaps counted twice. One box of
  // 60 clumps scatters by about 3.5 % from seed to seed (measured: 1165 +- 41 kg/m3 over six
  // seeds), so three single boxes of the mesh model spread by more than 10 % now and then: its
  // densities are means of two seeds. The uncorrected growth (50 % and 27 %) needs no more.
  std::map<std::string, std::vector<double>> rho;
  for (const char* model : {"uncorrected", "mesh"})
    for (int n : {10, 35, 75})
      rho[model].push_back(run("fill", props({{"mass_model", model}, {"spheres_per_clump", n}}), 60,
                               std::string(model) == "mesh" ? 2 : 1)
                               .scalar("bulk_density_kg_m3"));
  EXPECT_LT(rho["uncorrected"][0] * 1.15, rho["uncorrected"][1]);
  EXPECT_LT(rho["uncorrected"][1] * 1.10, rho["uncorrected"][2]);
  const auto [lo, hi] = std::minmax_element(rho["mesh"].begin(), rho["mesh"].end());
  EXPECT_LT(*hi / *lo, 1.10) << rho["mesh"][0] << " " << rho["mesh"][1] << " " << rho["mesh"][2];
}

TEST(Experiments, TheAngleOfReposeRisesWithFriction) {
  // The study's Fig. 6. At 200 clumps a few dozen stay on the platform, so one pile's angle
  // scatters by several degrees from seed to seed: measured over four seeds, friction 0.1 gave
  // 22.6 +- 1.3 deg and 0.9 gave 35.9 +- 4.3 deg (39.3 at full size). The means of three seeds
  // differ by 13 deg with a standard error of about 2.6; a rise of 4 deg is asked for.
  const double low = run("repose", props({{"contact.friction", 0.1}}), 200, 3).scalar("angle_deg");
  const double high = run("repose", props({{"contact.friction", 0.9}}), 200, 3).scalar("angle_deg");
  EXPECT_GT(high, low + 4) << low << " " << high;
}

TEST(Experiments, TheBulkStiffnessIsProportionalToKnOverAnEightfoldRangeWithinItsSeedNoise) {
  // The study found the bulk stiffness linear in the particle stiffness (0.17 to 9 MN/m). With
  // linear springs and a contact network that does not change with kn, it is proportional to kn:
  // a log slope of 1. A sample of 60 clumps carries the lid on a handful of them, so one
  // packing's stiffness scatters by 30 to 54 % from seed to seed, and the seeds' packings at two
  // kn are not alike enough to pair: the means of eight seeds at each end of an eightfold range
  // are compared, which fixes the log slope to about 0.12 (one standard error); 0.75 to 1.25
  // tells proportionality from a square root or a square. Measured on 2026-12-24 (eight seeds
  // each, kN/m): 65 at kn = 0.155 MN/m, 93 at 0.31, 160 at 0.62, 354 at 1.24, 753 at 2.48; a log
  // slope of 1.01 from 0.31 to 2.48. Softer than that it falls less than kn (K / kn 0.42 at
  // 0.155 MN/m against 0.26 to 0.30 from 0.31 up), which these runs do not explain
  // (docs/experiments.md).
  const auto r1 =
      run("compression", props({{"contact.kn_N_m", 3.1e5}, {"contact.ks_N_m", 3.1e5}}), 60, 8);
  const auto r2 =
      run("compression", props({{"contact.kn_N_m", 2.48e6}, {"contact.ks_N_m", 2.48e6}}), 60, 8);
  const double k1 = r1.scalar("bulk_stiffness_N_m"), k2 = r2.scalar("bulk_stiffness_N_m");
  const double log_slope = std::log(k2 / k1) / std::log(8.0);
  EXPECT_GT(log_slope, 0.75) << k1 << " " << k2;
  EXPECT_LT(log_slope, 1.25) << k1 << " " << k2;
}

TEST(Experiments, TheSlidingTesterReturnsTheWallFrictionItWasGivenWithinFivePercent) {
  for (double mu : {0.3, 0.62, 0.85}) {
    const double got =
        run("wall-friction", props({{"wall.friction", mu}}), 0).scalar("friction_coefficient");
    EXPECT_NEAR(got, mu, 0.05 * mu);
  }
}

// The roll-off rig is built so that only the clumps' shape and their rolling resistance set
// how far a dropped clump goes across the level plate, the angle at which it starts to move as
// the plate tilts and the time it takes to roll two sizes on: the plate's rubber is the rig's
// (the wall friction never acts), and each clump has a lane of its own (the particle friction
// never acts: both give the same run to the last bit). The calibration's surrogate takes the
// slopes in every other parameter as zero on this (dem::slope_prior).
TEST(Experiments, SingleClumpsRollLessAndTipLaterWithRollingResistanceAndNeitherFrictionActs) {
  const char* keys[] = {"angle_deg", "runout_time_s", "drop_travel_m"};
  const auto base = run("roll-off", props(), 24);
  const auto walls = run("roll-off", props({{"wall.friction", 0.3}}), 24);
  const auto particles = run("roll-off", props({{"contact.friction", 0.4}}), 24);
  for (const char* k : keys) {
    EXPECT_EQ(walls.scalar(k), base.scalar(k)) << k;
    EXPECT_EQ(particles.scalar(k), base.scalar(k)) << k;
  }
  // mu_r 0.5 (EPSD2). Measured at 40 clumps, three seeds each, mu_r 0 against 0.45
  // (2026-12-18): onsets 35.2 +- 0.4 against 41.6 +- 1.5 deg; 0.22 +- 0.01 against 0.34 +- 0.04
  // s to roll on; 0.126 +- 0.023 against 0.059 +- 0.008 m gone after the drop.
  const auto rolling =
      run("roll-off", props({{"contact.rolling", {{"model", "epsd2"}, {"coefficient", 0.5}}}}), 24);
  EXPECT_GT(rolling.scalar("angle_deg"), base.scalar("angle_deg") + 1);
  EXPECT_GT(rolling.scalar("runout_time_s"), 1.2 * base.scalar("runout_time_s"));
  EXPECT_LT(rolling.scalar("drop_travel_m"), 0.8 * base.scalar("drop_travel_m"));
  for (const char* k : keys)
    std::printf("%s: %.4g -> %.4g\n", k, base.scalar(k), rolling.scalar(k));
}

// A clump between platens carries the load on a few contacts in series. Linear springs: its
// stiffness does not change with the load, and doubling kn doubles it. Hertzian contacts
// (F ~ delta^3/2): the secant stiffness between loads four times apart grows by 4^(1/3) = 1.59,
// whatever the modulus.
TEST(Experiments, SingleClumpsBetweenPlatensStiffenWithLoadByFourToTheThirdOnlyWhenHertzian) {
  const auto linear = run("platen", props(), 0);
  EXPECT_NEAR(linear.scalar("stiffening"), 1.0, 0.1);
  EXPECT_GE(linear.scalar("clumps"), 10);
  const auto stiff =
      run("platen", props({{"contact.kn_N_m", 1.24e6}, {"contact.ks_N_m", 1.24e6}}), 0);
  EXPECT_NEAR(stiff.scalar("stiffness_N_m") / linear.scalar("stiffness_N_m"), 2.0, 0.1);
  const auto hertz = run("platen",
                         props({{"contact",
                                 {{"normal", "hertz_mindlin"},
                                  {"youngs_modulus_Pa", 5e9},
                                  {"poisson_ratio", 0.25},
                                  {"friction", 0.9},
                                  {"damping_ratio", 0.23}}}}),
                         0);
  EXPECT_NEAR(hertz.scalar("stiffening"), std::cbrt(4.0), 0.1);
  std::printf("platen stiffening: linear %.4f, Hertzian %.4f; stiffness ratio at 2 kn %.4f\n",
              linear.scalar("stiffening"), hertz.scalar("stiffening"),
              stiff.scalar("stiffness_N_m") / linear.scalar("stiffness_N_m"));
}

TEST(Experiments, SeveralSeedsGiveAMeanAndASpread) {
  const auto r = run("wall-friction", props(), 0, 3);
  EXPECT_GE(r.scalar("friction_coefficient_spread"), 0);
  EXPECT_NEAR(r.scalar("friction_coefficient"), 0.85, 0.05 * 0.85);
}

TEST(Experiments, BadPropertiesAndAnEmptyLibraryAreClearErrors) {
  auto message = [](const nlohmann::json& o) {
    try {
      props(o);
    } catch (const dem::DemError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message({{"contact.normal", "springy"}}),
            "props.json: /contact/normal: unknown normal model 'springy'");
  EXPECT_EQ(message({{"contact.friction", -0.1}}),
            "props.json: /contact/friction: friction must not be negative");
  EXPECT_EQ(message({{"wall.friction", -1}}),
            "props.json: /wall/friction: wall friction must not be negative");
  EXPECT_EQ(message({{"mass_model", "heavy"}}),
            "props.json: /mass_model: unknown mass model 'heavy'");
  EXPECT_EQ(message({{"spheres_per_clump", 2.5}}),
            "props.json: /spheres_per_clump: must be a whole number from 1 to 1000");
  EXPECT_EQ(message({{"colour", "red"}}), "props.json: /colour: unknown key 'colour'");
  nlohmann::json no_wall = {{"particle_density_kg_m3", 2610},
                            {"mass_model", "mesh"},
                            {"spheres_per_clump", 10},
                            {"contact", {{"kn_N_m", 1e5}}}};
  try {
    dem::read_properties(rockclump_cli::json_to_params(no_wall, "props.json"));
    FAIL();
  } catch (const dem::DemError& e) {
    EXPECT_EQ(std::string(e.what()), "props.json: missing 'wall'");
  }
  clumplib::Library empty;
  dem::ExperimentOptions o;
  try {
    dem::run_experiment("fill", empty, props(), o);
    FAIL();
  } catch (const dem::DemError& e) {
    EXPECT_EQ(std::string(e.what()), "the library has no templates");
  }
  try {
    dem::run_experiment("bake", library(), props(), o);
    FAIL();
  } catch (const dem::DemError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown experiment 'bake'"), std::string::npos);
  }
}

TEST(Experiments, AWiderHopperOpeningDischargesFasterAndLeavesLessBehind) {
  // A reduced hopper keeps the particles' size, so its openings are fewer particle diameters
  // wide than the study's and jam sooner. At 200 clumps the two narrower ones jam early most of
  // the time (four seeds: 0.69 +- 1.39 and 2.32 +- 1.50 kg/s, 7.96 and 7.52 of about 8 kg left;
  // the widest 8.8 +- 2.0 kg/s, 1.6 kg left), so which of those two jams first is chance in one
  // bed; the widest opening discharging faster and leaving less than both is not.
  const auto r = run("hopper", props(), 200);
  for (const char* narrow : {"0.25", "0.15"}) {
    EXPECT_GT(r.scalar("discharge_rate_0.40_m_kg_s"),
              r.scalar(std::string("discharge_rate_") + narrow + "_m_kg_s"))
        << narrow;
    EXPECT_LT(r.scalar("residual_mass_0.40_m_kg"),
              r.scalar(std::string("residual_mass_") + narrow + "_m_kg"))
        << narrow;
  }
}

namespace {

// An experiment's settings, as `--set KEY=VALUE` gives them.
dem::Params settings(
    std::initializer_list<std::pair<std::string, std::variant<double, std::string>>> kv) {
  dem::Params p("--set");
  for (const auto& [k, v] : kv) {
    dem::ParamValue pv;
    pv.where = "--set " + k;
    if (std::holds_alternative<double>(v))
      pv.value = std::get<double>(v);
    else
      pv.value = std::get<std::string>(v);
    p.set(k, pv);
  }
  return p;
}

std::string refusal(const std::string& experiment, const dem::Params& s) {
  dem::ExperimentOptions o;
  o.particles = 1;
  o.settings = s;
  try {
    dem::run_experiment(experiment, library(), props(), o);
  } catch (const dem::DemError& e) {
    return e.what();
  }
  return "accepted";
}

dem::ExperimentResult tunnel(const dem::Params& s, int particles, int seeds) {
  dem::ExperimentOptions o;
  o.particles = particles;
  o.seeds = seeds;
  o.settings = s;
  return dem::run_experiment("tunnel", library(), props(), o);
}

dem::ExperimentResult tunnel(const std::string& bed, double d_mm, int particles, int seeds) {
  return tunnel(settings({{"bed", bed}, {"method", std::string("tube")}, {"diameter_mm", d_mm}}),
                particles, seeds);
}

}  // namespace

TEST(Experiments, ExperimentSettingsAreCheckedBeforeAnythingRuns) {
  // Each of these would pour a bed for minutes if it were not refused first.
  EXPECT_EQ(refusal("tunnel", settings({{"bed", std::string("gravel")}})),
            "--set bed: unknown bed 'gravel'");
  EXPECT_EQ(refusal("tunnel", settings({{"colour", std::string("red")}})),
            "--set colour: unknown key 'colour'");
  EXPECT_EQ(refusal("tunnel", settings({{"diameter_mm", 500.0}})),
            "--set diameter_mm: must be between 5 and 200");
  EXPECT_EQ(refusal("tunnel", settings({{"tube_friction", -0.1}})),
            "--set tube_friction: must be between 0 and 2");
  EXPECT_EQ(refusal("tunnel",
                    settings({{"bed", std::string("layered")}, {"axis", std::string("vertical")}})),
            "--set bed: the layered bed is for horizontal tunnels");
  EXPECT_EQ(refusal("tunnel", settings({{"bed", std::string("annular")},
                                        {"method", std::string("excavation")}})),
            "--set bed: the annular bed is for vertical tubes");
  EXPECT_EQ(refusal("tunnel", settings({{"method", 3.0}})), "--set method: must be a string");
  // A count of steps is whole (2.5 was taken as 2), and a setting of the other method is not
  // ignored.
  EXPECT_EQ(refusal("tunnel", settings({{"method", std::string("excavation")}, {"steps", 2.5}})),
            "--set steps: must be a whole number from 1 to 12");
  EXPECT_EQ(refusal("tunnel", settings({{"steps", 4.0}})), "--set steps: is for method=excavation");
  EXPECT_EQ(
      refusal("tunnel", settings({{"method", std::string("excavation")}, {"diameter_mm", 15.0}})),
      "--set diameter_mm: is for method=tube");
  EXPECT_EQ(refusal("tunnel", settings({{"middle_layer_mm", 200.0}})),
            "--set middle_layer_mm: is for bed=layered");
  EXPECT_EQ(
      refusal("tunnel", settings({{"bed", std::string("layered")}, {"middle_layer_mm", 20.0}})),
      "--set middle_layer_mm: must be between 50 and 300");
  EXPECT_EQ(refusal("tunnel", settings({{"reduce", std::string("depth")}})),
            "--set reduce: unknown reduction 'depth'");
  EXPECT_EQ(refusal("tunnel", settings({{"axis", std::string("vertical")},
                                        {"reduce", std::string("width")}})),
            "--set reduce: is for axis=horizontal");
  // The reduced box is sized from the library, before anything is poured: at --particles 1 a
  // narrowed horizontal bed is 178 mm wide, and twelve 15 mm steps would dig past it.
  EXPECT_EQ(refusal("tunnel", settings({{"method", std::string("excavation")},
                                        {"reduce", std::string("width")},
                                        {"steps", 12.0}})),
            "--set steps: the zone's last width, 180 mm, is not inside the narrowed box's 178 mm");
  // So is a vertical bed's, narrowed around its tunnel to 141 mm: ten steps dug out every clump.
  EXPECT_EQ(refusal("tunnel", settings({{"method", std::string("excavation")},
                                        {"axis", std::string("vertical")},
                                        {"steps", 10.0}})),
            "--set steps: the zone's last width, 150 mm, is not inside the narrowed box's 141 mm");
  EXPECT_EQ(refusal("fill", settings({{"bed", std::string("layered")}})),
            "--set bed: unknown key 'bed'");
  EXPECT_EQ(refusal("compression", settings({{"lever_ratio", 0.0}})),
            "--set lever_ratio: must be between 0.1 and 100");
}

// The study's finding (sec. 5.1.3): its layered bed kept every 15 mm tunnel fully visible, its
// real bed mostly closed them. With the study's 100 mm scaled layer (about one scaled clump
// deep) our layered bed does not show it: clumps of the top layer come down through the
// scaled layer's voids to the tube and fall in when it goes, which is what the study blamed its
// own collapses on ("an insufficient number of large particles"). With a deeper scaled layer,
// lowered in lifts, they no longer reach the tube. At full size (docs/experiments.md) a 300 mm
// layer kept 7 of 8 tunnels fully visible against 0 of 8 real beds; a full-size bed takes 2 to 6
// minutes, too long for the suite. This is the shortest bed (178 mm along the tunnel) with a
// 200 mm layer, where over eight seeds the difference is smaller (6 of 8 fully visible against
// 4 of 8, free fractions 0.83 and 0.69): three seeds of each, a check that the model still shows
// the mechanism, not a measure of the effect. 475 s in the suite on two cores (labelled `long`).
TEST(LayeredBed, WithADeepScaledLayerItKeepsA15mmTunnelFullyVisibleMoreOftenThanTheRealBed) {
  const auto real = tunnel("real", 15, 1, 3);
  const auto layered = tunnel(
      settings(
          {{"bed", std::string("layered")}, {"diameter_mm", 15.0}, {"middle_layer_mm", 200.0}}),
      1, 3);
  EXPECT_GT(layered.scalar("fully_visible"), real.scalar("fully_visible"));
  EXPECT_GT(layered.scalar("free_fraction"), real.scalar("free_fraction"));
  EXPECT_GT(layered.scalar("free_fraction"), 0.9);  // the mean of the three beds
  // Few clumps of the top layer reached the tube through the deeper scaled layer.
  EXPECT_LT(layered.scalar("top_layer_clumps_by_tube"), 5);
}

// A reduced bed narrowed across its tunnel is as long as the study's and as wide as the
// shortened bed is long: the same clumps in the other direction.
TEST(Experiments, AReducedBedNarrowedAcrossItsTunnelKeepsTheStudysLength) {
  const auto shortened = tunnel("scaled", 30, 1, 1);
  const auto narrowed = tunnel(settings({{"bed", std::string("scaled")},
                                         {"diameter_mm", 30.0},
                                         {"reduce", std::string("width")}}),
                               1, 1);
  EXPECT_DOUBLE_EQ(shortened.scalar("box_width_m"), 0.3);
  EXPECT_DOUBLE_EQ(narrowed.scalar("box_length_m"), 0.3);
  EXPECT_LT(shortened.scalar("box_length_m"), 0.25);
  EXPECT_DOUBLE_EQ(narrowed.scalar("box_width_m"), shortened.scalar("box_length_m"));
  EXPECT_GT(narrowed.scalar("bed_clumps"), 4);
}

TEST(Experiments, ATubeStandingInAScaledBedKeepsItsSpaceFreeUntilItIsWithdrawn) {
  // Scaled clumps (x 3.2, about 100 mm) poured around a 30 mm tube, a few dozen per bed, so
  // several beds are cheap. While the tube stands no sphere reaches into its space: the
  // section is free but for the contacts' overlaps. Withdrawn, it can only lose that.
  const auto r = tunnel("scaled", 30, 1, 4);
  EXPECT_GT(r.scalar("free_fraction_with_tube"), 0.99);
  EXPECT_LE(r.scalar("free_fraction"), r.scalar("free_fraction_with_tube") + 1e-9);
  EXPECT_GT(r.scalar("bed_clumps"), 8);  // about 3.5 clumps across the 300 mm box, 2 along
  // Each collapsed clump came from above the tube or beside it: counted once (means over the
  // seeds).
  EXPECT_NEAR(r.scalar("collapsed_from_above") + r.scalar("collapsed_from_beside"),
              r.scalar("collapsed_clumps"), 1e-12);
}
