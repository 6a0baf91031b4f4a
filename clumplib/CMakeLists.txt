# clumplib: the contract between geometry and physics (clump templates, mass models, the
# library file, exports). Includes no project code.
add_library(clumplib STATIC
  src/Clump.cpp
  src/sphere_sum_mass.cpp
  src/atomic_write.cpp
  src/is_special_file.cpp
  src/Library.cpp
  src/library_io.cpp
  src/centred_body.cpp
  src/point_masses.cpp
  src/export_library.cpp
  src/export_liggghts.cpp
  src/export_lammps.cpp
  src/export_yade.cpp
  src/export_pfc3d.cpp
  src/export_vtk.cpp
  src/povray_scene.cpp)
target_include_directories(clumplib PUBLIC include PRIVATE src)
target_link_libraries(clumplib PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
