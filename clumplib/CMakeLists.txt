# clumplib: the contract between geometry and physics (clump templates, mass models, the
# library file, exports). Includes no project code.
add_library(clumplib STATIC
  src/Clump.cpp
  src/sphere_sum_mass.cpp
  src/atomic_write.cpp
  src/Library.cpp
  src/library_io.cpp)
target_include_directories(clumplib PUBLIC include PRIVATE src)
target_link_libraries(clumplib PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
