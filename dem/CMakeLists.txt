# dem: the rigid-clump DEM. Includes clumplib only (plus Eigen and TBB): walls come in as plain
# triangles, never as CGAL, assimp or OpenVDB types.
add_library(dem STATIC
  src/params.cpp
  src/world.cpp
  src/sphere_body.cpp
  src/scenario.cpp
  src/insert_clumps.cpp
  src/checkpoint.cpp
  src/output.cpp
  src/contact/registry.cpp
  src/contact/contact_law.cpp
  src/properties.cpp
  src/experiments/experiment.cpp
  src/experiments/lab.cpp
  src/experiments/fill.cpp
  src/experiments/repose.cpp
  src/experiments/compression.cpp
  src/experiments/wall_friction.cpp
  src/experiments/hopper.cpp
  src/experiments/roll_off.cpp
  src/experiments/platen.cpp
  src/experiments/tunnel.cpp
  src/tunnel_visibility.cpp
  src/pile_angle.cpp
  src/calibration/microproperties.cpp
  src/calibration/measured.cpp
  src/calibration/virtual_lab.cpp
  src/calibration/surrogate.cpp
  src/calibration/calibrate.cpp
  src/calibration/diagnose.cpp)
target_include_directories(dem PUBLIC include PRIVATE src)
target_link_libraries(dem PUBLIC clumplib Eigen3::Eigen PRIVATE TBB::tbb ${ROCKCLUMP_NLOPT})
