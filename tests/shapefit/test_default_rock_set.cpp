#include "shapefit/default_rock_set.h"

#include <gtest/gtest.h>

#include <map>

#include "meshio/check_mesh.h"
#include "meshio/mass_properties.h"
#include "shapefit/shape_descriptors.h"

// The embedded default follows the study's Table 1: 50 rocks, 8 equant, 10 long, 12 flat,
// 20 intermediate; per class Rmin and Rmax met and Rave to 0.1 mm; every rock a closed solid
// that lands in its class; mean equivalent diameter about 32 mm.
TEST(DefaultRockSet, FollowsTheStudysTableOne) {
  const auto rocks = shapefit::default_rock_set(2014, 50);
  ASSERT_EQ(rocks.size(), 50u);
  struct Stat {
    int n = 0;
    double rmin = 1, rmax = 0, rsum = 0;
  };
  std::map<std::string, Stat> by;
  double dsum = 0;
  for (const auto& r : rocks) {
    SCOPED_TRACE(r.name);
    EXPECT_NO_THROW(meshio::require_solid(meshio::check_mesh(r.mesh)));
    const auto mp = meshio::mass_properties(r.mesh);
    const auto d = shapefit::shape_descriptors(r.mesh, mp);
    EXPECT_EQ(d.shape_class, r.target_class);
    Stat& s = by[shapefit::shape_class_name(d.shape_class)];
    const double R = mp.equivalent_diameter_m / 2;
    ++s.n;
    s.rmin = std::min(s.rmin, R);
    s.rmax = std::max(s.rmax, R);
    s.rsum += R;
    dsum += mp.equivalent_diameter_m;
  }
  const std::map<std::string, std::array<double, 4>> table1 = {
      {"equant", {8, 10.4, 17.0, 13.2}},
      {"long", {10, 13.9, 21.2, 15.6}},
      {"flat", {12, 9.8, 19.3, 16.3}},
      {"intermediate", {20, 10.4, 21.3, 16.1}}};
  for (const auto& [name, t] : table1) {
    SCOPED_TRACE(name);
    const Stat& s = by[name];
    EXPECT_EQ(s.n, static_cast<int>(t[0]));
    EXPECT_NEAR(s.rmin * 1e3, t[1], 1e-6);
    EXPECT_NEAR(s.rmax * 1e3, t[2], 1e-6);
    EXPECT_NEAR(s.rsum / s.n * 1e3, t[3], 0.1);
  }
  EXPECT_NEAR(dsum / 50 * 1e3, 32.0, 1.5);
}

TEST(DefaultRockSet, IsDeterministicForASeed) {
  const auto a = shapefit::default_rock_set(9, 4), b = shapefit::default_rock_set(9, 4);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].mesh.V == b[i].mesh.V);
}
