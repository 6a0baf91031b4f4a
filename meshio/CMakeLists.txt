# meshio: scan files to checked, repaired, measured triangle meshes. Includes no project code.
add_library(meshio STATIC
  src/units.cpp
  src/weld_vertices.cpp
  src/load_mesh.cpp
  src/save_mesh.cpp
  src/check_mesh.cpp
  src/repair_mesh.cpp
  src/decimate_mesh.cpp
  src/mass_properties.cpp
  src/oriented_bounding_box.cpp
  src/cgal_mesh.cpp
  src/make_rock.cpp
  src/subdivide_mesh.cpp)
target_include_directories(meshio PUBLIC include PRIVATE src)
target_link_libraries(meshio PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL assimp::assimp)
