#include "shapefit/union_mesh.h"

#include <openvdb/tools/VolumeToMesh.h>

#include "meshio/weld_vertices.h"
#include "vdb.h"

namespace shapefit {

meshio::Mesh union_mesh(const std::vector<clumplib::Sphere>& spheres, double voxel_m) {
  const auto grid = detail::union_level_set(spheres, voxel_m);
  std::vector<openvdb::Vec3s> pts;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, pts, tris, quads, 0.0, 0.0);
  meshio::Mesh m;
  m.V.resize(static_cast<int>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) m.V.row(i) << pts[i].x(), pts[i].y(), pts[i].z();
  m.F.resize(static_cast<int>(tris.size() + 2 * quads.size()), 3);
  int f = 0;
  // OpenVDB winds its faces clockwise seen from outside: reverse them to point outward.
  for (const auto& t : tris) m.F.row(f++) << t[0], t[2], t[1];
  for (const auto& q : quads) {
    m.F.row(f++) << q[0], q[2], q[1];
    m.F.row(f++) << q[0], q[3], q[2];
  }
  return meshio::weld_vertices(m, 0.0);
}

}  // namespace shapefit
