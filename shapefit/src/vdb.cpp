#include "vdb.h"

#include <openvdb/tools/Composite.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/LevelSetMeasure.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/ParticlesToLevelSet.h>

#include <mutex>

namespace shapefit::detail {

void init_vdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::FloatGrid::Ptr mesh_level_set(const meshio::Mesh& mesh, double voxel_m,
                                       float interior_band_voxels, float exterior_band_voxels) {
  init_vdb();
  std::vector<openvdb::Vec3s> pts(mesh.V.rows());
  for (int i = 0; i < mesh.V.rows(); ++i)
    pts[i] = openvdb::Vec3s(static_cast<float>(mesh.V(i, 0)), static_cast<float>(mesh.V(i, 1)),
                            static_cast<float>(mesh.V(i, 2)));
  std::vector<openvdb::Vec3I> tris(mesh.F.rows());
  for (int f = 0; f < mesh.F.rows(); ++f)
    tris[f] = openvdb::Vec3I(mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2));
  const std::vector<openvdb::Vec4I> quads;
  auto xf = openvdb::math::Transform::createLinearTransform(voxel_m);
  return openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(
      *xf, pts, tris, quads, exterior_band_voxels, interior_band_voxels);
}

namespace {
struct SphereList {
  const std::vector<clumplib::Sphere>& s;
  using PosType = openvdb::Vec3R;
  size_t size() const { return s.size(); }
  void getPos(size_t n, openvdb::Vec3R& xyz) const {
    xyz = openvdb::Vec3R(s[n].centre_m.x(), s[n].centre_m.y(), s[n].centre_m.z());
  }
  void getPosRad(size_t n, openvdb::Vec3R& xyz, openvdb::Real& r) const {
    getPos(n, xyz);
    r = s[n].radius_m;
  }
};
}  // namespace

openvdb::FloatGrid::Ptr union_level_set(const std::vector<clumplib::Sphere>& spheres,
                                        double voxel_m) {
  init_vdb();
  auto grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxel_m, 3.0);
  openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid);
  raster.setRmin(0.0);
  raster.setRmax(1e30);
  SphereList list{spheres};
  raster.rasterizeSpheres(list);
  raster.finalize(true);
  return grid;
}

double level_set_volume(const openvdb::FloatGrid& grid) {
  if (grid.tree().activeVoxelCount() == 0 && grid.tree().activeTileCount() == 0) return 0.0;
  return openvdb::tools::levelSetVolume(grid);
}

double difference_volume(const openvdb::FloatGrid& a, const openvdb::FloatGrid& b) {
  auto d = openvdb::tools::csgDifferenceCopy(a, b);
  return std::max(0.0, level_set_volume(*d));
}

double sample(const openvdb::FloatGrid& grid, const Eigen::Vector3d& p) {
  openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> s(grid);
  return s.wsSample(openvdb::Vec3R(p.x(), p.y(), p.z()));
}

Eigen::Vector3d sample_gradient(const openvdb::FloatGrid& grid, const Eigen::Vector3d& p) {
  openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> s(grid);
  const double h = grid.voxelSize()[0];
  Eigen::Vector3d g;
  for (int d = 0; d < 3; ++d) {
    openvdb::Vec3R a(p.x(), p.y(), p.z()), b = a;
    a[d] += 0.5 * h;
    b[d] -= 0.5 * h;
    g[d] = (s.wsSample(a) - s.wsSample(b)) / h;
  }
  return g;
}

VoxelMoments interior_moments(const openvdb::FloatGrid& grid) {
  VoxelMoments m;
  auto mask = openvdb::tools::sdfInteriorMask(grid);
  const double h = grid.voxelSize()[0], dv = h * h * h;
  for (auto it = mask->cbeginValueOn(); it; ++it) {
    openvdb::CoordBBox box;
    it.getBoundingBox(box);
    // A tile stands for box.volume() voxels: integrate the box exactly.
    const openvdb::Vec3d lo = grid.indexToWorld(box.min().asVec3d() - openvdb::Vec3d(0.5));
    const openvdb::Vec3d hi = grid.indexToWorld(box.max().asVec3d() + openvdb::Vec3d(0.5));
    const Eigen::Vector3d a(lo.x(), lo.y(), lo.z()), b(hi.x(), hi.y(), hi.z());
    const Eigen::Vector3d c = 0.5 * (a + b), e = b - a;
    const double vol = e.prod();
    m.volume_m3 += vol;
    m.first += vol * c;
    m.second += vol * (c * c.transpose());
    m.second.diagonal() += vol * e.cwiseProduct(e) / 12.0;
  }
  (void)dv;
  return m;
}

}  // namespace shapefit::detail
