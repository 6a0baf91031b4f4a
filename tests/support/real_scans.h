// The real scans in ../shared/scans, with the units their SOURCE.md gives per file.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "meshio/units.h"

namespace testshapes {

struct RealScan {
  std::string path;
  meshio::Unit unit;
};

inline std::string shared_dir() { return ROCKCLUMP_SHARED_DIR; }

// Units per file, from the two SOURCE.md files: augmented-stacking: low_res_E34 and
// remeshed_high_res_A0 in mm, the others in m; stonepacking3d: cm, except stone_174..178 in m.
inline meshio::Unit scan_unit(const std::filesystem::path& p) {
  const std::string name = p.filename().string();
  if (p.parent_path().filename() == "augmented-stacking-quarry-stones")
    return (name == "low_res_E34.ply" || name == "remeshed_high_res_A0.ply") ? meshio::Unit::mm
                                                                             : meshio::Unit::m;
  const int id = std::stoi(name.substr(6, 3));
  return (id >= 174 && id <= 178) ? meshio::Unit::m : meshio::Unit::cm;
}

inline std::vector<RealScan> real_scans() {
  std::vector<RealScan> out;
  const std::filesystem::path root = std::filesystem::path(shared_dir()) / "scans";
  for (const auto& set : std::filesystem::directory_iterator(root))
    for (const auto& f : std::filesystem::directory_iterator(set.path())) {
      const std::string ext = f.path().extension().string();
      if (ext == ".ply" || ext == ".obj") out.push_back({f.path().string(), scan_unit(f.path())});
    }
  std::sort(out.begin(), out.end(),
            [](const RealScan& a, const RealScan& b) { return a.path < b.path; });
  return out;
}

}  // namespace testshapes
