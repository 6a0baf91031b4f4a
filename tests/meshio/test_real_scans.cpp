// Every real scan in ../shared/scans loads, is a closed solid after welding, and its volume
// matches an independent divergence-theorem sum.
#include <gtest/gtest.h>

#include "meshio/check_mesh.h"
#include "meshio/load_mesh.h"
#include "meshio/mass_properties.h"
#include "support/real_scans.h"
#include "support/shapes.h"

TEST(RealScans, AllFortySixLoadClosedAndAgreeWithAnIndependentVolumeTo1e9) {
  const auto scans = testshapes::real_scans();
  ASSERT_EQ(scans.size(), 46u) << "expected the 46 scans of ../shared/scans";
  for (const auto& s : scans) {
    SCOPED_TRACE(s.path);
    const meshio::Mesh m = meshio::load_mesh(s.path, s.unit);
    const meshio::MeshChecks c = meshio::check_mesh(m);
    EXPECT_TRUE(c.closed()) << c.boundary_edges << " boundary edges";
    EXPECT_TRUE(c.manifold());
    EXPECT_TRUE(c.oriented());
    EXPECT_TRUE(c.outward());
    EXPECT_EQ(c.components, 1);
    EXPECT_NO_THROW(meshio::require_solid(c));
    const meshio::MassProperties mp = meshio::mass_properties(m);
    EXPECT_NEAR(mp.volume_m3 / testshapes::divergence_volume(m), 1.0, 1e-9);
    // Units applied: these stones are 7 cm to 25 cm across (SOURCE.md).
    EXPECT_GT(mp.equivalent_diameter_m, 0.05);
    EXPECT_LT(mp.equivalent_diameter_m, 0.25);
  }
}
