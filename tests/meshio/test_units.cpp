#include "meshio/units.h"

#include <gtest/gtest.h>

#include "meshio/mesh_error.h"

TEST(Units, EveryUnitNameParsesBackToItselfAndScalesToMetresByItsPowerOfTen) {
  const std::pair<meshio::Unit, double> units[] = {
      {meshio::Unit::mm, 1e-3}, {meshio::Unit::cm, 1e-2}, {meshio::Unit::m, 1.0}};
  for (const auto& [u, metres] : units) {
    EXPECT_EQ(meshio::parse_unit(meshio::unit_name(u)), u);
    EXPECT_EQ(meshio::metres_per_unit(u), metres) << meshio::unit_name(u);
  }
}

TEST(Units, AUnitNotUnderstoodIsAMeshErrorThatNamesTheUnitsThatAre) {
  for (const char* bad : {"", "inch", "MM", "km", "mm "}) {
    try {
      meshio::parse_unit(bad);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const meshio::MeshError& e) {
      const std::string all = std::string(e.what()) + " " + e.hint();
      for (const char* good : {"mm", "cm", "m"})
        EXPECT_NE(all.find(good), std::string::npos) << all;
    }
  }
}
