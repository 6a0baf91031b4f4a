# shapefit: descriptors, classes, clump fits and their volumes and mass models.
# Includes meshio and clumplib only.
find_package(OpenVDB REQUIRED)
add_library(shapefit STATIC
  src/shape_class.cpp
  src/shape_descriptors.cpp
  src/default_rock_set.cpp
  src/body_frame.cpp
  src/surface_objective.cpp
  src/init_spheres.cpp
  src/optimise_spheres.cpp
  src/column_integrals.cpp
  src/clump_metrics.cpp
  src/clump_mass_models.cpp
  src/fit_clump.cpp
  src/mesh_distance.cpp
  src/union_mesh.cpp
  src/make_template.cpp
  src/vdb.cpp)
# The fit's objective is most of a fit's time, and its distance loops vectorise only without
# -frounding-math (which CGAL's target gives every source here) and without errno from sqrt.
# It calls no CGAL and nothing reads errno: the same results to the bit, about 10 % faster. It is
# also compiled a second time for AVX2 (src/surface_objective.cpp); with no fused multiply-adds
# (-ffp-contract=off) both copies round alike, so a fit gives the same bits on any x86-64.
set_source_files_properties(src/surface_objective.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-rounding-math;-ffp-contract=off")
target_include_directories(shapefit PUBLIC include PRIVATE src)
target_link_libraries(shapefit PUBLIC meshio clumplib Eigen3::Eigen PRIVATE CGAL::CGAL OpenVDB::openvdb ${ROCKCLUMP_NLOPT} TBB::tbb)
