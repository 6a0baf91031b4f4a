#include "shapefit/init_spheres.h"

#include <gtest/gtest.h>

#include "shapefit/mesh_distance.h"
#include "support/shapes.h"

namespace {

// A 40 x 20 x 20 mm box: its largest inscribed spheres have radius 10 mm, centred on the
// segment x in [10, 30] mm, y = z = 10 mm.
const meshio::Mesh kBox = testshapes::box(0.04, 0.02, 0.02);

}  // namespace

TEST(InitSpheres, RandomStartSpheresAreInsideAndEachTouchesTheSurfaceAndASeedRepeatsThem) {
  const shapefit::MeshDistance d(kBox, 0.0005);
  shapefit::InitOptions o;
  o.method = shapefit::InitMethod::random;
  o.seed = 7;
  const auto a = shapefit::init_spheres(d, 12, o), b = shapefit::init_spheres(d, 12, o);
  ASSERT_EQ(a.size(), 12u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].centre_m, b[i].centre_m);
    EXPECT_EQ(a[i].radius_m, b[i].radius_m);
    EXPECT_TRUE(d.inside(a[i].centre_m));
    EXPECT_GT(a[i].radius_m, 0);
    // The largest sphere at its centre: its radius is the centre's distance to the surface.
    EXPECT_NEAR(a[i].radius_m, d.surface_distance(a[i].centre_m), 1e-12);
  }
  o.seed = 8;
  const auto c = shapefit::init_spheres(d, 12, o);
  int same = 0;
  for (size_t i = 0; i < a.size(); ++i) same += a[i].centre_m == c[i].centre_m;
  EXPECT_LT(same, 12) << "another seed gave the same start";
}

TEST(InitSpheres, TheDistanceStartBeginsWithTheLargestInscribedSphere) {
  const double h = 0.0005;
  const shapefit::MeshDistance d(kBox, h);
  shapefit::InitOptions o;
  o.method = shapefit::InitMethod::distance;
  const auto s = shapefit::init_spheres(d, 3, o);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_NEAR(s[0].radius_m, 0.01, h);
  EXPECT_NEAR(s[0].centre_m.y(), 0.01, h);
  EXPECT_NEAR(s[0].centre_m.z(), 0.01, h);
  EXPECT_GE(s[0].centre_m.x(), 0.01 - h);
  EXPECT_LE(s[0].centre_m.x(), 0.03 + h);
  for (const auto& sp : s) {
    EXPECT_TRUE(d.inside(sp.centre_m));
    EXPECT_LE(sp.radius_m, d.surface_distance(sp.centre_m) + h);  // inscribed, to a voxel
    EXPECT_LE(sp.radius_m, s[0].radius_m);                        // the first is the largest
  }
}

TEST(InitSpheres, TheMethodsAreNamedAndAnUnknownNameIsRefused) {
  for (auto m : {shapefit::InitMethod::random, shapefit::InitMethod::distance})
    EXPECT_EQ(shapefit::parse_init_method(shapefit::init_method_name(m)), m);
  EXPECT_THROW(shapefit::parse_init_method("voronoi"), std::invalid_argument);
}
