#include "meshio/decimate_mesh.h"

#include <gtest/gtest.h>

#include "meshio/check_mesh.h"
#include "meshio/load_mesh.h"
#include "meshio/mass_properties.h"
#include "support/real_scans.h"
#include "support/shapes.h"

// The largest real scan (26,978 faces) at a quarter of its faces keeps its volume within 0.5 %
// and its principal dimensions within 1 %.
TEST(DecimateMesh, QuarterOfTheFacesKeepsVolumeAndPrincipalDimensionsOfARealScan) {
  const std::string path =
      testshapes::shared_dir() +
      "/scans/augmented-stacking-quarry-stones/073ac15d-8ad2-4758-9c8c-5f8339b97edb_Mesh.ply";
  const meshio::Mesh m = meshio::load_mesh(path, meshio::Unit::m);
  const int target = static_cast<int>(m.F.rows() / 4);
  const meshio::Mesh d = meshio::decimate_mesh(m, target);
  EXPECT_LE(d.F.rows(), target);
  EXPECT_GT(d.F.rows(), target * 0.9);
  EXPECT_NO_THROW(meshio::require_solid(meshio::check_mesh(d)));
  const auto a = meshio::mass_properties(m), b = meshio::mass_properties(d);
  EXPECT_NEAR(b.volume_m3 / a.volume_m3, 1.0, 0.005);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.principal_dims_m[k] / a.principal_dims_m[k], 1.0, 0.01);
}

TEST(DecimateMesh, FineSphereAtATenthOfItsFacesStaysWithinOnePercentInVolume) {
  const meshio::Mesh s = testshapes::icosphere(0.01, 5);  // 20,480 faces
  const meshio::Mesh d = meshio::decimate_mesh(s, 2048);
  EXPECT_NEAR(meshio::mass_properties(d).volume_m3 / meshio::mass_properties(s).volume_m3, 1.0,
              0.01);
}
