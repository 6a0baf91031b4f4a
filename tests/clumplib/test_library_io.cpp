#include "clumplib/library_io.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "meshio/make_rock.h"
#include "shapefit/make_template.h"
#include "support/temp_dir.h"

namespace {

clumplib::Library small_library() {
  clumplib::Library L;
  L.particle_density_kg_m3 = 2650;
  L.fit.spheres = {2, 5};
  shapefit::FitOptions o;
  o.density_kg_m3 = 2650;
  for (int k = 0; k < 2; ++k) {
    meshio::RockShape s;
    s.elongation = 0.5 + 0.3 * k;
    L.templates.push_back(shapefit::make_template(meshio::make_rock(s, 10 + k),
                                                  "rock" + std::to_string(k), "rock.stl",
                                                  "fnv1a64:0", "mm", {2, 5}, o));
  }
  L.classes = clumplib::class_statistics(L.templates);
  return L;
}

std::string error_of(const std::string& text) {
  try {
    clumplib::library_from_json(text, "lib.json");
  } catch (const clumplib::LibraryError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST(LibraryIo, BuildWriteReadGivesTheSameLibrary) {
  const clumplib::Library a = small_library();
  testshapes::TempDir d;
  clumplib::write_library(d.file("lib.json"), a);
  const clumplib::Library b = clumplib::read_library(d.file("lib.json"));
  ASSERT_EQ(b.templates.size(), a.templates.size());
  EXPECT_EQ(b.particle_density_kg_m3, 2650);
  for (size_t t = 0; t < a.templates.size(); ++t) {
    EXPECT_EQ(b.templates[t].shape_class, a.templates[t].shape_class);
    ASSERT_EQ(b.templates[t].clumps.size(), 2u);
    for (size_t c = 0; c < 2; ++c) {
      const auto &x = a.templates[t].clumps[c].clump, &y = b.templates[t].clumps[c].clump;
      ASSERT_EQ(x.spheres.size(), y.spheres.size());
      for (size_t s = 0; s < x.spheres.size(); ++s) {
        EXPECT_EQ(x.spheres[s].centre_m,
                  y.spheres[s].centre_m);  // JSON round-trips doubles exactly
        EXPECT_EQ(x.spheres[s].radius_m, y.spheres[s].radius_m);
      }
      for (auto k : clumplib::kMassModelKinds) {
        EXPECT_EQ(x.mass(k).mass_kg, y.mass(k).mass_kg);
        EXPECT_EQ(x.mass(k).inertia_kgm2, y.mass(k).inertia_kgm2);
      }
      EXPECT_EQ(x.metrics.volume_error_pct, y.metrics.volume_error_pct);
    }
  }
  EXPECT_EQ(b.classes.size(), a.classes.size());
}

TEST(LibraryIo, BadFilesGetAnErrorNamingTheField) {
  const std::string good = clumplib::library_to_json(small_library());
  auto edited = [&](auto f) {
    nlohmann::json j = nlohmann::json::parse(good);
    f(j);
    return j.dump();
  };
  EXPECT_NE(error_of(good.substr(0, good.size() / 2)).find("lib.json: not valid JSON (truncated?)"),
            std::string::npos);
  EXPECT_EQ(error_of(edited([](nlohmann::json& j) { j["version"] = 7; })),
            "lib.json: version: is 7; this rockclump reads version 1");
  EXPECT_EQ(error_of(edited([](nlohmann::json& j) { j["templates"][1].erase("class"); })),
            "lib.json: templates/1/class: missing");
  EXPECT_EQ(error_of(edited([](nlohmann::json& j) {
              j["templates"][0]["clumps"][1]["spheres_m"][0][3] = NAN;
            })),
            "lib.json: templates/0/clumps/1/spheres_m/0/3: is NaN or infinite");
  EXPECT_EQ(
      error_of(edited([](nlohmann::json& j) { j["material"]["particle_density_kg_m3"] = -1; })),
      "lib.json: material/particle_density_kg_m3: must be positive");
  EXPECT_EQ(error_of(edited([](nlohmann::json& j) { j["format"] = "other"; })),
            "lib.json: format: is not 'rockclump-library': not a clump library");
  EXPECT_EQ(error_of(edited([](nlohmann::json& j) {
              j["templates"][0]["clumps"][0]["mass_models"]["mesh"]["inertia_kgm2"][0][1] = 1.0;
            })),
            "lib.json: templates/0/clumps/0/mass_models/mesh/inertia_kgm2: must be symmetric");
}

TEST(LibraryIo, ClassStatisticsAreTableOneOfTheTemplates) {
  std::vector<clumplib::Template> t(3);
  t[0].shape_class = "flat", t[0].equivalent_diameter_m = 0.02;
  t[1].shape_class = "flat", t[1].equivalent_diameter_m = 0.04;
  t[2].shape_class = "long", t[2].equivalent_diameter_m = 0.03;
  const auto s = clumplib::class_statistics(t);
  EXPECT_NEAR(s.at("flat").fraction, 2.0 / 3, 1e-12);
  EXPECT_NEAR(s.at("flat").rmin_m, 0.01, 1e-15);
  EXPECT_NEAR(s.at("flat").rmax_m, 0.02, 1e-15);
  EXPECT_NEAR(s.at("flat").rave_m, 0.015, 1e-15);
  EXPECT_EQ(s.at("long").count, 1);
}
