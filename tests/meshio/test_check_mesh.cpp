#include "meshio/check_mesh.h"

#include <gtest/gtest.h>

#include "meshio/mesh_error.h"
#include "meshio/weld_vertices.h"
#include "support/broken.h"

using namespace testshapes;

TEST(CheckMesh, CubeIsAClosedManifoldOutwardSolidOfOneComponent) {
  const auto c = meshio::check_mesh(box(1, 2, 3));
  EXPECT_TRUE(c.closed() && c.manifold() && c.oriented() && c.outward());
  EXPECT_EQ(c.components, 1);
  EXPECT_EQ(c.self_intersecting_pairs, 0);
  EXPECT_NEAR(c.signed_volume_m3, 6.0, 1e-12);
  EXPECT_NO_THROW(meshio::require_solid(c));
}

TEST(CheckMesh, MissingFaceLeavesThreeBoundaryEdges) {
  const auto c = meshio::check_mesh(drop_face(box(1, 1, 1), 0));
  EXPECT_EQ(c.boundary_edges, 3);
  EXPECT_THROW(meshio::require_solid(c), meshio::MeshError);
}

TEST(CheckMesh, OneFlippedFaceMakesThreeMisorientedEdges) {
  const auto c = meshio::check_mesh(flip_face(box(1, 1, 1), 4));
  EXPECT_EQ(c.misoriented_edges, 3);
  EXPECT_TRUE(c.closed());
}

TEST(CheckMesh, InsideOutCubeHasNegativeVolume) {
  const auto c = meshio::check_mesh(inside_out(box(1, 1, 1)));
  EXPECT_TRUE(c.oriented());
  EXPECT_NEAR(c.signed_volume_m3, -1.0, 1e-12);
  try {
    meshio::require_solid(c);
    FAIL();
  } catch (const meshio::MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("inside out"), std::string::npos);
  }
}

TEST(CheckMesh, EdgeSharedByFourFacesIsNonManifold) {
  const auto c = meshio::check_mesh(cubes_sharing_an_edge());
  EXPECT_EQ(c.non_manifold_edges, 1);
}

TEST(CheckMesh, TwoSeparateCubesAreTwoComponents) {
  const auto two = join(box(1, 1, 1), transformed(box(1, 1, 1), Eigen::Matrix3d::Identity(),
                                                  Eigen::Vector3d(3, 0, 0)));
  EXPECT_EQ(meshio::check_mesh(two).components, 2);
}

TEST(CheckMesh, BackToBackTrianglesEncloseNoVolume) {
  const auto c = meshio::check_mesh(flat_sheet());
  EXPECT_TRUE(c.closed());
  EXPECT_TRUE(c.flat());
}

TEST(CheckMesh, InterpenetratingCubesSelfIntersect) {
  const auto two = join(box(1, 1, 1), transformed(box(1, 1, 1), Eigen::Matrix3d::Identity(),
                                                  Eigen::Vector3d(0.5, 0.5, 0.5)));
  EXPECT_GT(meshio::check_mesh(two).self_intersecting_pairs, 0);
}

TEST(CheckMesh, RepeatedIndexIsADegenerateFace) {
  meshio::Mesh m = box(1, 1, 1);
  m.F.conservativeResize(13, 3);
  m.F.row(12) << 0, 0, 1;
  EXPECT_EQ(meshio::check_mesh(m).degenerate_faces, 1);
}
