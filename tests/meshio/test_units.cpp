#include "meshio/units.h"

#include <gtest/gtest.h>

#include "meshio/mesh_error.h"

TEST(Units, EveryUnitNameParsesBackToItselfAndScalesToMetresByItsDefinition) {
  // The inch is 25.4 mm exactly (1959).
  const std::pair<meshio::Unit, double> units[] = {{meshio::Unit::um, 1e-6},
                                                   {meshio::Unit::mm, 1e-3},
                                                   {meshio::Unit::cm, 1e-2},
                                                   {meshio::Unit::m, 1.0},
                                                   {meshio::Unit::in, 0.0254}};
  for (const auto& [u, metres] : units) {
    EXPECT_EQ(meshio::parse_unit(meshio::unit_name(u)), u);
    EXPECT_EQ(meshio::metres_per_unit(u), metres) << meshio::unit_name(u);
  }
}

TEST(Units, AUnitNotUnderstoodIsAMeshErrorThatNamesTheUnitsThatAre) {
  for (const char* bad : {"", "inch", "MM", "km", "mm ", "µm"}) {
    try {
      meshio::parse_unit(bad);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const meshio::MeshError& e) {
      const std::string all = std::string(e.what()) + " " + e.hint();
      for (const char* good : {"um", "mm", "cm", "m", "in"})
        EXPECT_NE(all.find(good), std::string::npos) << all;
    }
  }
}
