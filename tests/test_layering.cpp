// The include edges between the project's folders point one way (see README): clumplib and
// meshio include no project code, shapefit includes meshio and clumplib, dem includes clumplib
// only and no CGAL, assimp or OpenVDB, tools may include everything.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

TEST(Layering, IncludeEdgesBetweenFoldersPointOneWay) {
  namespace fs = std::filesystem;
  const fs::path root = ROCKCLUMP_SOURCE_DIR;
  const std::set<std::string> project = {"meshio", "shapefit", "clumplib", "dem", "tools"};
  const std::map<std::string, std::set<std::string>> allowed = {
      {"meshio", {"meshio"}},
      {"clumplib", {"clumplib"}},
      {"shapefit", {"shapefit", "meshio", "clumplib"}},
      {"dem", {"dem", "clumplib"}},
      {"tools", {"tools", "meshio", "shapefit", "clumplib", "dem"}},
  };
  const std::regex include(R"re(^\s*#\s*include\s*[<"]([A-Za-z_]+)/)re");
  int files = 0;
  for (const auto& [folder, ok] : allowed) {
    if (!fs::exists(root / folder)) continue;
    for (const auto& e : fs::recursive_directory_iterator(root / folder)) {
      const std::string ext = e.path().extension().string();
      if (ext != ".h" && ext != ".hpp" && ext != ".cpp") continue;
      ++files;
      std::ifstream in(e.path());
      std::string line;
      while (std::getline(in, line)) {
        std::smatch m;
        if (!std::regex_search(line, m, include)) continue;
        const std::string target = m[1];
        if (project.count(target)) {
          EXPECT_TRUE(ok.count(target)) << e.path() << " includes " << target << ": " << line;
        }
        if (folder == "dem") {
          EXPECT_TRUE(target != "CGAL" && target != "assimp" && target != "openvdb")
              << e.path() << " includes " << target << ": dem takes plain data only";
        }
      }
    }
  }
  EXPECT_GT(files, 10);
}
