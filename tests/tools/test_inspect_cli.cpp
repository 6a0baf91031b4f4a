// rockclump inspect on the bad-input corpus (tests/corpus/bad, made by make_bad_corpus.py) and on
// good files: one clear line per bad file, exit code 2, the other files still processed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "support/real_scans.h"
#include "support/run.h"

namespace {

const std::string kBad = std::string(ROCKCLUMP_SOURCE_DIR) + "/tests/corpus/bad/";

struct BadCase {
  std::string file;
  std::string message;  // a fragment of the expected message
  bool repairable;
};

const std::vector<BadCase> kCorpus = {
    {"empty.stl", "file is empty", false},
    {"truncated_binary.stl", "binary STL is truncated: its header claims 12 triangles", false},
    {"count_larger_than_file.stl", "binary STL is truncated: its header claims 13 triangles",
     false},
    {"huge_claimed_count.stl", "claims 4294967295 triangles, far more than", false},
    {"huge_claimed_count.ply", "PLY header claims 4000000000 vertex elements", false},
    {"nan_coordinate.obj", "NaN or infinite coordinate", false},
    {"inf_coordinate.ply", "vertex 3 has a NaN or infinite coordinate", false},
    {"index_out_of_range.off", "OFF face 11 uses vertex 9 but there are only 8", false},
    {"index_out_of_range.obj", "face uses vertex 42 but the file has 8", false},
    {"index_out_of_range.ply", "out of range", false},
    {"open_mesh.stl", "mesh is not closed: 3 boundary edges", true},
    {"inside_out.stl", "mesh is inside out", true},
    {"misoriented_face.off", "faces are not consistently oriented: 3 edges", true},
    {"non_manifold_edge.obj", "mesh is not manifold: 1 edges shared by more than two faces", true},
    {"flat_zero_volume.off", "mesh encloses no volume", false},
    {"two_components.obj", "mesh has 2 separate components", true},
    {"garbage.stl", "not a valid STL", false},
    {"garbage.ply", "PLY header has no end_header", false},
    {"garbage.obj", "OBJ file holds a NUL byte", false},
    {"unknown_extension.xyz", "unknown extension '.xyz'", false},
    {"a_directory.stl", "is a directory", false},
    {"does_not_exist.stl", "file does not exist", false},
};

}  // namespace

TEST(InspectCli, EachBadFileGetsOneErrorLineWithAHintAndExitCodeTwo) {
  for (const BadCase& c : kCorpus) {
    SCOPED_TRACE(c.file);
    const auto r = testshapes::run_rockclump("inspect '" + kBad + c.file + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(r.out.empty());
    // Exactly one line: error: FILE: what (hint)
    const std::regex line(
        "error: " +
        std::regex_replace(kBad + c.file, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
        ": [^\n]+ \\([^\n]+\\)\n");
    EXPECT_TRUE(std::regex_match(r.err, line)) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
}

TEST(InspectCli, RepairFixesTheFixableAndSaysWhatItDid) {
  for (const BadCase& c : kCorpus) {
    SCOPED_TRACE(c.file);
    const auto r = testshapes::run_rockclump("inspect --repair --json '" + kBad + c.file + "'");
    if (!c.repairable) {
      EXPECT_EQ(r.exit_code, 2);
      continue;
    }
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("repaired: " + kBad + c.file + ": "), std::string::npos) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["closed"].get<bool>() && j["manifold"].get<bool>() && j["oriented"].get<bool>());
    EXPECT_NEAR(j["volume_m3"].get<double>(), 1e-6, 1e-12) << "the 10 mm cube comes back";
    EXPECT_FALSE(j["repairs"].empty());
  }
}

TEST(InspectCli, ABadFileInABatchDoesNotStopTheOthers) {
  const std::string good =
      testshapes::shared_dir() + "/scans/stonepacking3d-natural-stones/stone_006.obj";
  const auto r = testshapes::run_rockclump("inspect --json --unit cm '" + kBad + "empty.stl' '" +
                                           good + "' '" + kBad + "garbage.stl'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["file"], good);
}

TEST(InspectCli, JsonHasEveryDocumentedKeyInSIUnits) {
  const std::string good =
      testshapes::shared_dir() + "/scans/stonepacking3d-natural-stones/stone_006.obj";
  const auto r = testshapes::run_rockclump("inspect --json --unit cm '" + good + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"file",
                        "unit",
                        "vertices",
                        "faces",
                        "closed",
                        "manifold",
                        "oriented",
                        "self_intersecting",
                        "components",
                        "volume_m3",
                        "area_m2",
                        "centroid_m",
                        "inertia_per_density_m5",
                        "principal_moments_per_density_m5",
                        "principal_dims_m",
                        "equivalent_diameter_m",
                        "shape_class",
                        "elongation",
                        "flatness",
                        "obb_dims_m"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["unit"], "cm");
  // SOURCE.md: stone_006 is 12.02 x 9.364 x 7.688 cm, d_eq 8.766 cm, Zingg equant.
  EXPECT_NEAR(j["equivalent_diameter_m"].get<double>(), 0.08766, 0.0001);
  EXPECT_NEAR(j["principal_dims_m"][0].get<double>(), 0.1202, 0.0002);
  EXPECT_EQ(j["shape_class"], "equant");
  const auto& m = j["principal_moments_per_density_m5"];
  EXPECT_LE(m[0].get<double>(), m[1].get<double>());
  EXPECT_LE(m[1].get<double>(), m[2].get<double>());
}

TEST(InspectCli, UnknownUnitIsAClearError) {
  const auto r = testshapes::run_rockclump("inspect --unit inch '" + kBad + "empty.stl'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: --unit: unit 'inch' is not understood (use um, mm, cm, m or in)"),
            std::string::npos)
      << r.err;
}
