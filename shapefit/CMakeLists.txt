# shapefit: descriptors, classes, clump fits and their volumes and mass models.
# Includes meshio and clumplib only.
add_library(shapefit
  src/shape_class.cpp
  src/shape_descriptors.cpp
  src/default_rock_set.cpp)
target_include_directories(shapefit PUBLIC include PRIVATE src)
target_link_libraries(shapefit PUBLIC meshio Eigen3::Eigen PRIVATE CGAL::CGAL)
