// rockclump library build on a few real scans plus a broken file: exit 1, the broken one named,
// the others in the library; show prints Table 1.
#include <gtest/gtest.h>

#include "clumplib/library_io.h"
#include "support/real_scans.h"
#include "support/run.h"

TEST(LibraryCli, BrokenFileIsNamedAndSkippedAndTheRestIsWritten) {
  testshapes::TempDir d;
  const std::string S = testshapes::shared_dir() + "/scans/stonepacking3d-natural-stones/";
  const std::string bad = std::string(ROCKCLUMP_SOURCE_DIR) + "/tests/corpus/bad/inside_out.stl";
  const auto r = testshapes::run_rockclump(
      "library build '" + S + "stone_006.obj' '" + S + "stone_014.obj' '" + bad + "' '" + S +
      "stone_036.obj' --unit cm -n 4,8 -o '" + d.file("lib.json") + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("error: " + bad + ": mesh is inside out"), std::string::npos) << r.err;
  const clumplib::Library L = clumplib::read_library(d.file("lib.json"));
  ASSERT_EQ(L.templates.size(), 3u);
  for (const auto& t : L.templates) {
    EXPECT_EQ(t.clumps.size(), 2u);
    EXPECT_EQ(t.unit, "cm");
    EXPECT_EQ(t.content_hash.rfind("fnv1a64:", 0), 0u);
  }
  const auto show = testshapes::run_rockclump("library show '" + d.file("lib.json") + "'");
  EXPECT_EQ(show.exit_code, 0);
  EXPECT_NE(show.out.find("Rave mm"), std::string::npos);
}

TEST(LibraryCli, AllGoodMeansExitZeroAndNoTemporaryFilesLeft) {
  testshapes::TempDir d;
  const std::string rock = std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/default/rock_01_equant.stl";
  const auto r = testshapes::run_rockclump("library build '" + rock + "' -n 3 -o '" +
                                           d.file("lib.json") + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(d.path())) (void)e, ++files;
  EXPECT_EQ(files, 1);
}

TEST(LibraryCli, ShowRefusesABadLibraryNamingTheField) {
  testshapes::TempDir d;
  const std::string f = d.write("lib.json", R"({"format": "rockclump-library", "version": 1})");
  const auto r = testshapes::run_rockclump("library show '" + f + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("material: missing"), std::string::npos) << r.err;
}

// A library is written only if its own reader would take it: a density in g/cm3 (2.61) is
// refused before any fit, and nothing is written (it used to write a library that `library show`
// then refused).
TEST(LibraryCli, BuildRefusesADensityTheLibraryFileCannotHold) {
  testshapes::TempDir d;
  const std::string rock = std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/default/rock_01_equant.stl";
  for (const char* rho : {"2.61", "50", "40000"}) {
    SCOPED_TRACE(rho);
    const auto r = testshapes::run_rockclump("library build '" + rock + "' -n 3 --density " + rho +
                                             " -o '" + d.file("lib.json") + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err,
              "error: --density: must be 100 to 30000 kg/m3 (check the unit; rock is about "
              "2600)\n");
    EXPECT_FALSE(std::filesystem::exists(d.file("lib.json")));
  }
}
