#include "shapefit/union_mesh.h"

#include <gtest/gtest.h>

#include "meshio/check_mesh.h"
#include "meshio/mass_properties.h"

TEST(UnionMesh, SphereSurfaceIsClosedOutwardAndEnclosesTheBallsVolume) {
  const double r = 0.01;
  const meshio::Mesh m = shapefit::union_mesh({{Eigen::Vector3d(0.001, 0.002, 0.003), r}}, r / 40);
  const auto c = meshio::check_mesh(m);
  EXPECT_TRUE(c.closed() && c.manifold() && c.oriented() && c.outward());
  EXPECT_NEAR(meshio::mass_properties(m).volume_m3 / (4.0 / 3 * M_PI * r * r * r), 1.0, 0.01);
}
