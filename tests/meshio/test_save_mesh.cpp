#include "meshio/save_mesh.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "meshio/load_mesh.h"
#include "meshio/mass_properties.h"
#include "meshio/mesh_error.h"
#include "support/shapes.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;

TEST(SaveMesh, AMeshWrittenInAnyUnitReadsBackInThatUnitWithItsVolume) {
  // A 30 x 20 x 10 mm box away from the origin. STL stores float32 coordinates: about 1e-7 of
  // the coordinates' size. OFF is written as decimal text.
  const meshio::Mesh m = testshapes::transformed(testshapes::box(0.03, 0.02, 0.01),
                                                 Eigen::Matrix3d::Identity(), {0.25, -0.1, 0.04});
  const double V = 0.03 * 0.02 * 0.01;
  testshapes::TempDir dir;
  for (const char* ext : {".stl", ".off"})
    for (meshio::Unit u : {meshio::Unit::um, meshio::Unit::mm, meshio::Unit::cm, meshio::Unit::m,
                           meshio::Unit::in}) {
      const std::string path = dir.file("box_" + meshio::unit_name(u) + ext);
      meshio::save_mesh(m, path, u);
      const meshio::Mesh back = meshio::load_mesh(path, u);
      ASSERT_EQ(back.F.rows(), m.F.rows()) << path;
      EXPECT_NEAR(meshio::mass_properties(back).volume_m3 / V, 1.0, 1e-4) << path;
      EXPECT_LT(
          (meshio::mass_properties(back).centroid_m - Eigen::Vector3d(0.265, -0.09, 0.045)).norm(),
          1e-7)
          << path;
    }
}

TEST(SaveMesh, AFileThatCannotBeWrittenIsAMeshErrorAndLeavesNothingBehind) {
  testshapes::TempDir dir;
  // No such folder: nothing can be created there.
  const std::string missing = dir.file("no_such_folder/box.stl");
  EXPECT_THROW(meshio::save_mesh(testshapes::box(1, 1, 1), missing), meshio::MeshError);
  EXPECT_FALSE(fs::exists(missing));
  // A folder in the file's place: the whole file is written beside it and cannot replace it;
  // the written file is removed, and the folder is left as it was.
  const std::string taken = dir.file("taken.off");
  fs::create_directory(taken);
  EXPECT_THROW(meshio::save_mesh(testshapes::box(1, 1, 1), taken), meshio::MeshError);
  EXPECT_TRUE(fs::is_directory(taken));
  EXPECT_TRUE(fs::is_empty(taken));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) entries += e.path() != taken;
  EXPECT_EQ(entries, 0) << "a temporary file was left behind";
}

TEST(SaveMesh, OnlyStlAndOffAreWrittenAndAnyOtherNameIsRefusedBeforeAnythingIsWritten) {
  testshapes::TempDir dir;
  for (const char* name : {"box.ply", "box.obj", "box"}) {
    EXPECT_THROW(meshio::save_mesh(testshapes::box(1, 1, 1), dir.file(name)), meshio::MeshError)
        << name;
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));
}
