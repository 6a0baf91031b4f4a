// rockclump experiment and rockclump sweep from the command line: results as JSON and files,
// the grid's table and plot, and bad input as one error line with exit code 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/run.h"

namespace {

std::string library(const testshapes::TempDir& d) {
  const std::string S = std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/default/";
  const auto r = testshapes::run_rockclump(
      "library build '" + S + "rock_01_equant.stl' '" + S + "rock_12_long.stl' '" + S +
      "rock_25_flat.stl' -n 10 -o '" + d.file("lib.json") + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return d.file("lib.json");
}

const char* kProps = R"({"particle_density_kg_m3": 2610, "mass_model": "mesh",
  "spheres_per_clump": 10, "contact": {"normal": "linear", "kn_N_m": 6.2e5, "ks_N_m": 6.2e5,
  "friction": 0.9, "damping_ratio": 0.23, "rolling": {"model": "none"}}, "wall": {"friction": 0.6}})";

}  // namespace

TEST(ExperimentCli, TheSlidingTesterPrintsJsonAndWritesItsResult) {
  testshapes::TempDir d;
  const std::string lib = library(d), props = d.write("props.json", kProps);
  const auto r =
      testshapes::run_rockclump("experiment wall-friction --library '" + lib + "' --props '" +
                                props + "' --json -o '" + d.file("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["friction_coefficient"].get<double>(), 0.6, 0.03);
  EXPECT_TRUE(std::filesystem::exists(d.file("out/wall-friction_result.json")));
  EXPECT_TRUE(std::filesystem::exists(d.file("out/wall_friction_seed1.vtk")));
}

TEST(ExperimentCli, TwoSeedsAreTheMeanOfTheFirstSeedAndTheSecond) {
  // --first-seed S runs seeds S, S + 1, ...: seeds added later, or run side by side, are the
  // same runs as one run over all of them.
  testshapes::TempDir d;
  const std::string lib = library(d), props = d.write("props.json", kProps);
  auto mu = [&](const std::string& args) {
    const auto r = testshapes::run_rockclump("experiment wall-friction --library '" + lib +
                                             "' --props '" + props + "' --json " + args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out)["friction_coefficient"].get<double>();
  };
  const double first = mu(""), second = mu("--first-seed 2"), both = mu("--seeds 2");
  EXPECT_NE(first, second);  // nine other clumps on the plate
  EXPECT_NEAR(both, (first + second) / 2, 1e-12);
  const auto bad = testshapes::run_rockclump("experiment wall-friction --library '" + lib +
                                             "' --props '" + props + "' --first-seed 0");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "error: --first-seed: must be at least 1 (e.g. 3)\n");
}

TEST(ExperimentCli, BadPropertiesGetOneErrorLineNamingTheKey) {
  testshapes::TempDir d;
  const std::string lib = library(d);
  std::string bad = kProps;
  bad.replace(bad.find("\"linear\""), 8, "\"springy\"");
  const std::string props = d.write("props.json", bad);
  const auto r =
      testshapes::run_rockclump("experiment fill --library '" + lib + "' --props '" + props + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "error: " + props +
                       ": /contact/normal: unknown normal model 'springy' (one of: none, linear, "
                       "hertz_mindlin)\n");
}

TEST(ExperimentCli, ATunnelInAScaledBedWritesItsStagesAndSnapshots) {
  testshapes::TempDir d;
  const std::string lib = library(d), props = d.write("props.json", kProps);
  const auto r = testshapes::run_rockclump(
      "experiment tunnel --set bed=scaled --set diameter_mm=30 --particles 1 --library '" + lib +
      "' --props '" + props + "' --json -o '" + d.file("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["free_fraction_with_tube"].get<double>(), 0.99);
  EXPECT_TRUE(std::filesystem::exists(d.file("out/tunnel_stages.csv")));
  EXPECT_TRUE(std::filesystem::exists(d.file("out/tunnel_seed1_removed.vtk")));
  // Beside each snapshot its triangle walls: the box's floor and four sides, two triangles each
  // (the tube, a cylinder, is not a triangle wall).
  const std::string walls = testshapes::slurp(d.file("out/tunnel_seed1_removed_walls.vtk"));
  EXPECT_NE(walls.find("POLYGONS 10 40\n"), std::string::npos) << walls.substr(0, 300);
}

TEST(ExperimentCli, BadSettingsGetOneErrorLineBeforeAnythingRuns) {
  testshapes::TempDir d;
  const std::string lib = library(d), props = d.write("props.json", kProps);
  const std::string base = " --library '" + lib + "' --props '" + props + "'";
  auto err = [&](const std::string& args) {
    const auto r = testshapes::run_rockclump("experiment " + args + base);
    EXPECT_EQ(r.exit_code, 2) << args;
    return r.err;
  };
  EXPECT_EQ(err("tunnel --set bed"),
            "error: --set bed: expected KEY=VALUE (e.g. --set bed=layered)\n");
  EXPECT_EQ(err("tunnel --set bed=gravel"),
            "error: --set bed=gravel: unknown bed 'gravel' (one of real, scaled, layered, "
            "annular)\n");
  EXPECT_EQ(err("fill --set bed=layered"),
            "error: --set bed=layered: unknown key 'bed' (check the spelling; see "
            "docs/experiments.md)\n");
  EXPECT_EQ(err("tunnel --set diameter_mm=wide"),
            "error: --set diameter_mm=wide: must be a number (e.g. 0.5)\n");
  EXPECT_EQ(err("bake"),
            "error: bake: unknown experiment (one of: fill, repose, compression, wall-friction, "
            "hopper, roll-off, platen, tunnel)\n");
}

// A box scaled to three clumps is narrower than the largest rock: the error line (after the
// progress line) says how far the pour got and how large the rock is beside the box.
TEST(ExperimentCli, APourIntoABoxTooSmallForItsRocksSaysHowFarItGotAndHowLargeTheyAre) {
  testshapes::TempDir d;
  const std::string lib = library(d), props = d.write("props.json", kProps);
  const auto r = testshapes::run_rockclump("experiment fill --particles 3 --library '" + lib +
                                           "' --props '" + props + "'");
  EXPECT_EQ(r.exit_code, 2);
  const std::string& tiny = r.err;
  EXPECT_NE(tiny.find(" of the 3 needed are in after 3 s of pouring (the pouring region is "),
            std::string::npos)
      << tiny;
  EXPECT_NE(tiny.find("(a container scaled to a few clumps can be too small for them: raise "
                      "--particles, or use a larger container)\n"),
            std::string::npos)
      << tiny;
}

// The plot is drawn into any folder the user names: gnuplot runs in it and its script names
// the files alone ("O'Brien's scans" closed the script's quoted path, and there was no plot).
TEST(SweepCli, AFolderWithAQuoteInItsNameStillGetsItsPlot) {
  testshapes::TempDir d;
  const std::string lib = library(d), props = d.write("props.json", kProps);
  const std::string out = d.file("O'Brien's scans");
  const auto r =
      testshapes::run_rockclump_limited({"sweep", "wall-friction", "--library", lib, "--props",
                                         props, "--vary", "wall.friction=0.3,0.6", "-o", out},
                                        {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(std::filesystem::file_size(out + "/sweep.png"), 1000u);
}

TEST(SweepCli, AGridOfWallFrictionsGivesATableAndAPlot) {
  testshapes::TempDir d;
  const std::string lib = library(d), props = d.write("props.json", kProps);
  const auto r = testshapes::run_rockclump(
      "sweep wall-friction --library '" + lib + "' --props '" + props +
      "' --vary wall.friction=0.3:0.9:3 --vary mass_model=union,mesh -o '" + d.file("sw") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = nlohmann::json::parse(testshapes::slurp(d.file("sw/sweep.json")));
  ASSERT_EQ(rows.size(), 6u);
  for (const auto& row : rows)
    EXPECT_NEAR(row["friction_coefficient"].get<double>(), row["wall.friction"].get<double>(),
                0.05 * row["wall.friction"].get<double>());
  EXPECT_EQ(testshapes::slurp(d.file("sw/sweep.csv")).substr(0, 30),
            "wall.friction,mass_model,angle");
  EXPECT_EQ(testshapes::slurp(d.file("sw/sweep.png")).substr(1, 3), "PNG");
  const auto bad =
      testshapes::run_rockclump("sweep wall-friction --library '" + lib + "' --props '" + props +
                                "' --vary wall.friction=0.3:" + " -o '" + d.file("x") + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("[wall.friction=0.3:]: /wall/friction: must be a number"),
            std::string::npos)
      << bad.err;
  const auto range =
      testshapes::run_rockclump("sweep wall-friction --library '" + lib + "' --props '" + props +
                                "' --vary wall.friction=0.3:0.9:0 -o '" + d.file("z") + "'");
  EXPECT_EQ(range.exit_code, 2);
  EXPECT_NE(range.err.find("error: --vary: 'wall.friction=0.3:0.9:0': a range is FROM:TO:COUNT"),
            std::string::npos)
      << range.err;
  const auto neg =
      testshapes::run_rockclump("sweep wall-friction --library '" + lib + "' --props '" + props +
                                "' --vary wall.friction=-1,0.5 -o '" + d.file("y") + "'");
  EXPECT_EQ(neg.exit_code, 2);
  EXPECT_NE(neg.err.find("wall friction must not be negative"), std::string::npos) << neg.err;
  // A grid is the product of its axes: three of 1000 values are refused before any memory goes
  // to them (they filled 8 GB), and a key varied twice is not left to the last --vary.
  const auto huge = testshapes::run_rockclump(
      "sweep wall-friction --library '" + lib + "' --props '" + props +
      "' --vary wall.friction=0.1:1:1000 --vary contact.friction=0.1:1:1000 --vary "
      "contact.damping_ratio=0.1:0.5:1000 -o '" +
      d.file("h") + "'");
  EXPECT_EQ(huge.exit_code, 2);
  EXPECT_EQ(huge.err,
            "error: --vary: a grid of 1e+09 points, more than 10000 (fewer values, or split the "
            "sweep into several)\n");
  const auto twice =
      testshapes::run_rockclump("sweep wall-friction --library '" + lib + "' --props '" + props +
                                "' --vary wall.friction=0.3,0.6 --vary "
                                "wall.friction=0.9 -o '" +
                                d.file("t") + "'");
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_EQ(twice.err,
            "error: --vary: 'wall.friction' is varied twice (give all its values in one --vary)\n");
  EXPECT_FALSE(std::filesystem::exists(d.file("h")));
}

// The study compares 10, 35 and 75 spheres per clump: a library without one of them is refused
// before any test runs (all 27 ran into errors, and the table was written full of NaN).
TEST(StudyCli, ALibraryWithoutTheStudysThreeSizesIsRefusedBeforeAnyTestRuns) {
  testshapes::TempDir d;
  const std::string lib = library(d), props = d.write("props.json", kProps);
  const auto r =
      testshapes::run_rockclump_limited({"study", "clump-accuracy", "--library", lib, "--props",
                                         props, "--particles", "10", "-o", d.file("st")},
                                        {});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "error: " + lib +
                       ": template rock_01_equant has no clump of 35 spheres: the study compares "
                       "10, 35 and 75 (build the library with -n 10,35,75)\n");
  EXPECT_FALSE(std::filesystem::exists(d.file("st")));
}
