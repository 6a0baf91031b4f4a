#include "shapefit/make_template.h"

#include <gtest/gtest.h>

#include "meshio/subdivide_mesh.h"
#include "support/shapes.h"

TEST(MakeTemplate, AFlatBoxGivesAFlatTemplateWithAClumpPerNInOrderAndTheBoxsVolume) {
  // 30 x 25 x 10 mm: I/L = 0.83 > 2/3 and S/I = 0.4 < 2/3, flat by the Zingg rule.
  const double a = 0.03, b = 0.025, c = 0.01, V = a * b * c;
  const meshio::Mesh scan = meshio::subdivide_mesh(testshapes::box(a, b, c), 3);
  shapefit::FitOptions o;
  o.spheres = 99;  // ignored: the Ns are given
  const clumplib::Template t =
      shapefit::make_template(scan, "box", "scans/box.stl", "fnv1a64:0123", "mm", {2, 5}, o);
  EXPECT_EQ(t.name, "box");
  EXPECT_EQ(t.source, "scans/box.stl");
  EXPECT_EQ(t.content_hash, "fnv1a64:0123");
  EXPECT_EQ(t.unit, "mm");
  EXPECT_EQ(t.shape_class, "flat");
  EXPECT_NEAR(t.elongation, b / a, 1e-9);
  EXPECT_NEAR(t.flatness, c / b, 1e-9);
  EXPECT_NEAR(t.mesh_volume_m3, V, 1e-18);
  EXPECT_NEAR(t.equivalent_diameter_m, std::cbrt(6 * V / M_PI), 1e-12);
  ASSERT_EQ(t.clumps.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const int n = i == 0 ? 2 : 5;
    EXPECT_EQ(t.clumps[i].spheres, n);
    EXPECT_EQ(t.clumps[i].clump.spheres.size(), static_cast<size_t>(n));
    EXPECT_NEAR(t.clumps[i].clump.metrics.mesh_volume_m3, V, 1e-18);
    // In the body frame: the clump's spheres are about the centre of mass, within the box's
    // half-diagonal.
    for (const auto& s : t.clumps[i].clump.spheres)
      EXPECT_LT(s.centre_m.norm(), 0.5 * std::sqrt(a * a + b * b + c * c));
  }
  // More spheres fit the box's surface no worse.
  EXPECT_LE(t.clumps[1].clump.metrics.rms_surface_distance_m,
            t.clumps[0].clump.metrics.rms_surface_distance_m * 1.0001);
}
