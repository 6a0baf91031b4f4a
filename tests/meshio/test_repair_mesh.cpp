#include "meshio/repair_mesh.h"

#include <gtest/gtest.h>

#include "meshio/check_mesh.h"
#include "meshio/mass_properties.h"
#include "support/broken.h"

using namespace testshapes;

namespace {
meshio::Mesh repaired(const meshio::Mesh& m, std::vector<std::string>& changes) {
  meshio::Mesh r = meshio::repair_mesh(m, changes);
  EXPECT_NO_THROW(meshio::require_solid(meshio::check_mesh(r)));
  return r;
}
}  // namespace

TEST(RepairMesh, FillsASmallHoleAndRestoresTheVolume) {
  std::vector<std::string> changes;
  const meshio::Mesh r = repaired(drop_face(box(1, 1, 1), 3), changes);
  EXPECT_NEAR(meshio::mass_properties(r).volume_m3, 1.0, 1e-12);
  ASSERT_FALSE(changes.empty());
  EXPECT_NE(changes[0].find("filled 1 holes"), std::string::npos) << changes[0];
}

TEST(RepairMesh, TurnsAnInsideOutMeshOutward) {
  std::vector<std::string> changes;
  const meshio::Mesh r = repaired(inside_out(box(1, 1, 1)), changes);
  EXPECT_NEAR(meshio::mass_properties(r).volume_m3, 1.0, 1e-12);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_NE(changes[0].find("outward"), std::string::npos);
}

TEST(RepairMesh, MakesAFlippedFaceConsistent) {
  std::vector<std::string> changes;
  const meshio::Mesh r = repaired(flip_face(box(1, 1, 1), 5), changes);
  EXPECT_NEAR(meshio::mass_properties(r).volume_m3, 1.0, 1e-12);
  EXPECT_FALSE(changes.empty());
}

TEST(RepairMesh, KeepsTheLargestOfTwoComponents) {
  std::vector<std::string> changes;
  const auto two = join(box(1, 1, 1), transformed(box(2, 2, 2), Eigen::Matrix3d::Identity(),
                                                  Eigen::Vector3d(5, 0, 0)));
  const meshio::Mesh r = repaired(two, changes);
  EXPECT_NEAR(meshio::mass_properties(r).volume_m3, 8.0, 1e-12);
}

TEST(RepairMesh, ChangesNothingOnAGoodMesh) {
  std::vector<std::string> changes;
  repaired(box(1, 2, 3), changes);
  EXPECT_TRUE(changes.empty());
}
