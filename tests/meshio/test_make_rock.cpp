#include "meshio/make_rock.h"

#include <gtest/gtest.h>

#include "meshio/check_mesh.h"
#include "meshio/mass_properties.h"

TEST(MakeRock, IsAClosedSolidOfTheRequestedEquivalentDiameter) {
  meshio::RockShape s;
  s.equivalent_diameter_m = 0.032;
  const meshio::Mesh m = meshio::make_rock(s, 3);
  EXPECT_NO_THROW(meshio::require_solid(meshio::check_mesh(m)));
  EXPECT_NEAR(meshio::mass_properties(m).equivalent_diameter_m, 0.032, 1e-12);
}

TEST(MakeRock, SameSeedSameRockOtherSeedOtherRock) {
  const meshio::Mesh a = meshio::make_rock({}, 5), b = meshio::make_rock({}, 5),
                     c = meshio::make_rock({}, 6);
  EXPECT_TRUE(a.V == b.V);
  EXPECT_FALSE(a.V.rows() == c.V.rows() && a.V == c.V);
}
