// Pictures for the report, rendered by POV-Ray from clumplib's scenes: orchestration only.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "clumplib/Library.h"
#include "clumplib/povray_scene.h"

namespace rockclump_cli {

// Writes dir/<stem>.pov and renders dir/<stem>.png (anti-aliased). Returns an empty string on
// success, else what went wrong (POV-Ray missing or failing; its log is dir/<stem>.log).
std::string render_povray(const std::filesystem::path& dir, const std::string& stem,
                          const std::string& scene, const clumplib::PictureSize& size);

struct ClumpPicture {
  std::string template_name, shape_class;
  std::filesystem::path png;                    // empty when it could not be rendered
  std::vector<int> spheres;                     // the clumps shown, left to right after the scan
  std::vector<double> missing_plus_excess_pct;  // of each clump
  std::string error;
};

// One picture per shape class present (the template nearest its class's median equivalent
// diameter): the scan beside its clumps with every N of the library, into dir.
std::vector<ClumpPicture> render_clump_pictures(const clumplib::Library& lib,
                                                const std::filesystem::path& dir);

// Renders a VTK snapshot (dem's legacy POLYDATA: sphere centres, radius_m, body) as
// dir/<stem>.png, seen from `view`, with the walls of NAME_walls.vtk beside it (translucent)
// when with_walls. Returns an empty string on success, else what went wrong.
std::string render_snapshot_picture(const std::filesystem::path& snapshot,
                                    const std::filesystem::path& dir, const std::string& stem,
                                    const Eigen::Vector3d& view = Eigen::Vector3d(0.3, 1, -0.45),
                                    bool with_walls = true);

}  // namespace rockclump_cli
