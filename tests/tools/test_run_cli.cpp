// rockclump run on a handful of scans: the report is written, its numbers are those of the JSON
// outputs, its plot is an inline PNG, a bad scan is reported and the rest go on, and a second run
// skips the stages that are up to date; the exports for every engine are written.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/run.h"

TEST(RunCli, ReportShowsTheJsonNumbersAndAnInlinePlotAndRerunsSkipFreshStages) {
  testshapes::TempDir d;
  const std::filesystem::path scans = d.path() / "scans";
  std::filesystem::create_directories(scans);
  for (const char* f :
       {"rock_01_equant.stl", "rock_12_long.stl", "rock_25_flat.stl", "rock_40_intermediate.stl"})
    std::filesystem::copy_file(std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/default/" + f,
                               scans / f);
  std::filesystem::copy_file(std::string(ROCKCLUMP_SOURCE_DIR) + "/tests/corpus/bad/open_mesh.stl",
                             scans / "open_mesh.stl");
  const std::string out = d.file("out");
  const auto r = testshapes::run_rockclump("run '" + scans.string() + "' -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;  // one bad scan
  EXPECT_NE(r.err.find("open_mesh.stl: mesh is not closed"), std::string::npos) << r.err;
  const std::string html = testshapes::slurp(out + "/report.html");
  ASSERT_FALSE(html.empty());
  const auto t1 = nlohmann::json::parse(testshapes::slurp(out + "/table1.json"));
  for (auto it = t1.begin(); it != t1.end(); ++it) {
    const std::string row = "<tr><td>" + it.key() + "</td><td>" +
                            it.value()["percent"].get<std::string>() + "</td><td>" +
                            it.value()["rmin_mm"].get<std::string>() + "</td><td>" +
                            it.value()["rmax_mm"].get<std::string>() + "</td><td>" +
                            it.value()["rave_mm"].get<std::string>() + "</td>";
    EXPECT_NE(html.find(row), std::string::npos) << row;
  }
  const auto ve = nlohmann::json::parse(testshapes::slurp(out + "/volume_error.json"));
  for (auto c = ve.begin(); c != ve.end(); ++c)
    for (auto n = c.value().begin(); n != c.value().end(); ++n)
      EXPECT_NE(html.find("<tr><td>" + c.key() + "</td><td>" + n.key() + "</td><td>" +
                          n.value()["volume_error_pct"].get<std::string>() + "</td>"),
                std::string::npos);
  // An inline PNG: base64 of the PNG signature starts with iVBORw0KGgo.
  EXPECT_NE(html.find("src='data:image/png;base64,iVBORw0KGgo"), std::string::npos);
  EXPECT_NE(html.find("open_mesh.stl"), std::string::npos) << "the bad scan is listed";
  const auto again = testshapes::run_rockclump("run '" + scans.string() + "' -o '" + out + "'");
  EXPECT_NE(again.err.find("[2/4] library  up to date"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("[3/4] exports  up to date"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("[4/4] report   up to date"), std::string::npos) << again.err;
  // The exports: one folder per engine at N = 10, VTK at every N, each with its templates.
  for (const char* f : {"liggghts_n10/templates.liggghts", "lammps_n10/clumps.lammps",
                        "yade_n10/clumps.py", "pfc3d_n10/clumps.p3dat", "vtk_n10/library.vtm",
                        "vtk_n35/rock_01_equant_mesh.vtp", "vtk_n75/gallery.vtp"})
    EXPECT_TRUE(std::filesystem::exists(out + "/exports/" + f)) << f;
  EXPECT_NE(html.find("exports/"), std::string::npos);
}
