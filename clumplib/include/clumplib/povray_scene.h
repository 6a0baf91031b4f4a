// POV-Ray 3.7 scenes for the report's pictures: a scanned rock beside its clumps, and a set of
// spheres (a DEM snapshot) with its walls. The scenes are plain text; rendering them is the
// caller's business (`povray +Iscene.pov +Oscene.png -D`). Lengths are written in mm, because
// POV-Ray's fixed intersection tolerances (about 1e-6 scene units) are too coarse at metre scale.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "clumplib/Library.h"
#include "clumplib/export_library.h"

namespace clumplib {

struct PictureSize {
  int width_px = 1200, height_px = 330;
};

// Inputs: a template; the rock's surface in the scan's frame (vertices in m, triangles; empty:
// the rock panel is left out); the numbers of spheres to show (each must be in the template);
// the image size. Output: a scene with the rock and then one clump per N, left to right, all in
// the body frame (principal axes), at one scale, seen from the same oblique direction; the
// spheres of a clump in alternating colours so that overlaps show. Throws ExportError naming the
// template when an N is missing.
std::string povray_clump_scene(const Template& t, const SourceMesh& rock_m,
                               const std::vector<int>& spheres, const PictureSize& size);

// A sphere of a snapshot, world frame (m), and the body it belongs to (for its colour).
struct SnapshotSphere {
  Eigen::Vector3d centre_m;
  double radius_m = 0;
  int body = 0;
};

// Inputs: spheres; wall triangles (world frame, m; drawn translucent); the image size; the
// viewing direction (default: obliquely from the front (-y) and above; along an axis, e.g.
// +x, the orthographic view shows what can be seen through the bed, as through a tunnel).
// Output: a scene framing every sphere, with a floor; each body in one colour of a palette.
std::string povray_snapshot_scene(const std::vector<SnapshotSphere>& spheres,
                                  const std::vector<std::array<Eigen::Vector3d, 3>>& walls_m,
                                  const PictureSize& size,
                                  const Eigen::Vector3d& view = Eigen::Vector3d(0.3, 1, -0.45));

}  // namespace clumplib
