// rockclump fit: the JSON it promises, and clear errors for what it cannot fit.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/real_scans.h"
#include "support/run.h"

namespace {
const std::string kBad = std::string(ROCKCLUMP_SOURCE_DIR) + "/tests/corpus/bad/";
const std::string kRock = std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/default/rock_03_equant.stl";
}  // namespace

TEST(FitCli, JsonHasTheDocumentedKeysAndSpheresInTheScansCoordinates) {
  testshapes::TempDir dir;
  const auto r =
      testshapes::run_rockclump("fit '" + kRock + "' -n 10 --json -o '" + dir.file("c.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k :
       {"spheres_m", "volume_error_pct", "missing_volume_pct", "excess_volume_pct",
        "rms_surface_distance_m", "max_surface_distance_m", "mesh_volume_m3", "union_volume_m3",
        "sphere_volume_sum_m3", "mass_models", "shape_class", "seconds"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["spheres_m"].size(), 10u);
  for (const char* m : {"uncorrected", "union", "mesh"}) {
    EXPECT_GT(j["mass_models"][m]["mass_kg"].get<double>(), 0);
    EXPECT_EQ(j["mass_models"][m]["inertia_kgm2"].size(), 3u);
  }
  // The default rocks are centred at the origin of their STL: the mesh mass model's centre of
  // mass, reported in scan coordinates, is there too.
  const auto& c = j["mass_models"]["mesh"]["centre_of_mass_m"];
  EXPECT_LT(std::hypot(c[0].get<double>(), c[1].get<double>(), c[2].get<double>()), 1e-6);
  EXPECT_EQ(nlohmann::json::parse(testshapes::slurp(dir.file("c.json")))["spheres_m"],
            j["spheres_m"]);
  // Uncorrected counts overlaps twice: heavier than the rock.
  EXPECT_GT(j["mass_models"]["uncorrected"]["mass_kg"].get<double>(),
            j["mass_models"]["mesh"]["mass_kg"].get<double>());
}

TEST(FitCli, OpenMeshIsRefusedBeforeFittingAndRepairedOnRequest) {
  const auto r = testshapes::run_rockclump("fit '" + kBad + "open_mesh.stl' -n 2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("mesh is not closed"), std::string::npos) << r.err;
  const auto ok = testshapes::run_rockclump("fit '" + kBad + "open_mesh.stl' -n 2 --repair --json");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(FitCli, BadSphereCountsDensitiesAndUnitsAreClearErrors) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"-n 0", "error: -n: the number of spheres must be between 1 and 1000, not 0"},
      {"-n 5000", "error: -n: the number of spheres must be between 1 and 1000, not 5000"},
      {"-n 10 --density -3", "error: --density: must be 100 to 30000 kg/m3"},
      // 2.61 (g/cm3): the library file would refuse it.
      {"-n 10 --density 2.61", "error: --density: must be 100 to 30000 kg/m3"},
      {"-n 1e3", "error: rockclump fit: Could not convert: --spheres = 1e3"},
      {"-n 10 --unit furlong", "error: --unit: unit 'furlong' is not understood"},
      {"-n 10 --init magic", "error: --init: unknown init method 'magic'"},
      {"--tolerance 0", "error: --tolerance: must be a percentage between 0 and 100"},
      {"", "error: fit: give -n N or --tolerance PCT"},
  };
  for (const auto& [args, msg] : cases) {
    SCOPED_TRACE(args);
    const auto r = testshapes::run_rockclump("fit '" + kRock + "' " + args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find(msg), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(FitCli, ToleranceModeReportsTheSpheresItNeeded) {
  const auto r = testshapes::run_rockclump("fit '" + kRock + "' --tolerance 25 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["tolerance_met"].get<bool>());
  EXPECT_LT(j["missing_volume_pct"].get<double>() + j["excess_volume_pct"].get<double>(), 25.0);
}
