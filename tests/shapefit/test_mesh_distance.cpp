#include "shapefit/mesh_distance.h"

#include <gtest/gtest.h>

#include "support/shapes.h"

namespace {

// A cube of side 2 cm centred on the origin, each face split along a diagonal.
meshio::Mesh cube() {
  return testshapes::transformed(testshapes::box(0.02, 0.02, 0.02), Eigen::Matrix3d::Identity(),
                                 Eigen::Vector3d::Constant(-0.01));
}

}  // namespace

TEST(MeshDistance, DistancesToACubeAreToItsNearestFaceEdgeOrCorner) {
  const shapefit::MeshDistance d(cube(), 0.001);
  EXPECT_NEAR(d.surface_distance(Eigen::Vector3d::Zero()), 0.01, 1e-15);
  Eigen::Vector3d g;
  // Inside, nearest the face x = +1 cm: -(distance), gradient outward along +x.
  EXPECT_NEAR(d.signed_distance({0.006, 0.002, -0.001}, &g), -0.004, 1e-15);
  EXPECT_LT((g - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  // Outside beside a face, and beyond an edge (3-4-5): the nearest point is on the edge.
  EXPECT_NEAR(d.signed_distance({0.013, 0, 0}, &g), 0.003, 1e-15);
  EXPECT_LT((g - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_NEAR(d.signed_distance({0.013, 0.014, 0.002}, &g), 0.005, 1e-15);
  EXPECT_LT((g - Eigen::Vector3d(0.6, 0.8, 0)).norm(), 1e-12);
  // Beyond a corner.
  EXPECT_NEAR(d.surface_distance({0.011, -0.012, 0.012}), std::sqrt(1e-6 + 4e-6 + 4e-6), 1e-15);
}

TEST(MeshDistance, InsideIsInsideEvenOnRaysThatGrazeEdgesAndCorners) {
  const shapefit::MeshDistance d(cube(), 0.001);
  // On the diagonals and mid-planes, where a ray along an axis meets edges and vertices.
  for (double s : {0.0, 0.003, 0.0099}) {
    EXPECT_TRUE(d.inside({s, s, s})) << s;
    EXPECT_TRUE(d.inside({s, 0, 0})) << s;
    EXPECT_TRUE(d.inside({0, -s, s})) << s;
  }
  for (double s : {0.0101, 0.02}) {
    EXPECT_FALSE(d.inside({s, 0, 0})) << s;
    EXPECT_FALSE(d.inside({s, s, s})) << s;
    EXPECT_FALSE(d.inside({0, -s, 0})) << s;
  }
}

TEST(MeshDistance, TheInteriorGridFillsTheCubeWithDepthsWithinAVoxelOfTheExactOnes) {
  // The cube's faces lie on the grid's planes (1 mm voxels, faces at +-10 mm), so centres fall
  // on the surface: none of those is taken as inside.
  const double h = 0.001;
  const shapefit::MeshDistance d(cube(), h);
  const auto voxels = d.interior_voxels();
  // About (2 cm / 1 mm)^3 = 8000 centres inside, give or take the surface layer.
  EXPECT_GT(voxels.size(), 0.8 * 8000);
  EXPECT_LT(voxels.size(), 1.2 * 8000);
  double deepest = 0;
  for (const auto& v : voxels) {
    ASSERT_TRUE(d.inside(v.centre_m)) << v.centre_m.transpose() << " depth " << v.depth_m;
    ASSERT_GT(v.depth_m, 0);
    EXPECT_NEAR(v.depth_m, d.surface_distance(v.centre_m), h);
    deepest = std::max(deepest, v.depth_m);
  }
  EXPECT_NEAR(deepest, 0.01, h);
}
