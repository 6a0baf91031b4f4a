#include "meshio/weld_vertices.h"

#include <gtest/gtest.h>

#include "support/shapes.h"

// A triangle soup (3 vertices per face, as STL stores it) welds back to the 8 cube corners.
TEST(WeldVertices, TriangleSoupOfACubeWeldsToEightCorners) {
  const meshio::Mesh cube = testshapes::box(1, 1, 1);
  meshio::Mesh soup;
  soup.V.resize(36, 3);
  soup.F.resize(12, 3);
  for (int f = 0; f < 12; ++f)
    for (int k = 0; k < 3; ++k) {
      soup.V.row(3 * f + k) = cube.V.row(cube.F(f, k));
      soup.F(f, k) = 3 * f + k;
    }
  const meshio::Mesh w = meshio::weld_vertices(soup);
  EXPECT_EQ(w.V.rows(), 8);
  EXPECT_EQ(w.F.rows(), 12);
}

TEST(WeldVertices, ToleranceMergesNearbyPointsOnly) {
  meshio::Mesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1e-7, 0, 0, 1, 0, 0, 0, 1, 0;
  m.F.resize(2, 3);
  m.F << 0, 2, 3, 1, 2, 3;
  EXPECT_EQ(meshio::weld_vertices(m, 0.0).V.rows(), 4);
  EXPECT_EQ(meshio::weld_vertices(m, 1e-6).V.rows(), 3);
}

TEST(WeldVertices, UnreferencedVerticesAreDropped) {
  meshio::Mesh m = testshapes::box(1, 1, 1);
  m.V.conservativeResize(9, 3);
  m.V.row(8) << 5, 5, 5;
  EXPECT_EQ(meshio::weld_vertices(m).V.rows(), 8);
}
