# Tests mirror the library headers one to one (tests/meshio/test_load_mesh.cpp for
# meshio/load_mesh.h, ...). Real scans are read from ../shared/scans, never copied.
set(ROCKCLUMP_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared folder beside the checkout")
include(GoogleTest)
# Seconds per test, a guard against a hang; the sanitized build runs a few times slower. The
# longest tests (the diagnoses) took 560 to 960 s at ctest -j 2 on 2026-12-20, so 1800 leaves
# room for a slower machine.
if(ROCKCLUMP_SANITIZE)
  set(ROCKCLUMP_TEST_TIMEOUT 3600)
else()
  set(ROCKCLUMP_TEST_TIMEOUT 1800)
endif()

# rockclump_test(NAME [COST C] [LONG SUITES] SOURCES...): COST starts the target's tests before
# cheaper ones (ctest runs higher costs first, and a clean checkout has no timings of its own), so
# the minutes-long lab tests do not run alone at the end. The gtest suites named by LONG (joined
# by ":") get the label `long`: `tools/bootstrap test` runs them with the rest, and
# `QUICK=1 tools/bootstrap test` leaves them out (about half the suite's time on two cores).
function(rockclump_test name)
  cmake_parse_arguments(ARG "" "COST;LONG" "" ${ARGN})
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE GTest::gtest_main meshio shapefit clumplib dem nlohmann_json::nlohmann_json TBB::tbb)
  target_compile_definitions(${name} PRIVATE
    ROCKCLUMP_SHARED_DIR="${ROCKCLUMP_SHARED_DIR}"
    ROCKCLUMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROCKCLUMP_EXE="$<TARGET_FILE:rockclump>")
  add_dependencies(${name} rockclump)
  if(ARG_LONG)
    string(REPLACE ":" ".*:" long_filter "${ARG_LONG}.*")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 TEST_FILTER "-${long_filter}"
      PROPERTIES TIMEOUT ${ROCKCLUMP_TEST_TIMEOUT} COST ${ARG_COST})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 TEST_FILTER "${long_filter}"
      PROPERTIES TIMEOUT ${ROCKCLUMP_TEST_TIMEOUT} COST ${ARG_COST} LABELS long)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120
      PROPERTIES TIMEOUT ${ROCKCLUMP_TEST_TIMEOUT} COST ${ARG_COST})
  endif()
endfunction()

rockclump_test(test_meshio
  meshio/test_mass_properties.cpp
  meshio/test_load_mesh.cpp
  meshio/test_check_mesh.cpp
  meshio/test_weld_vertices.cpp
  meshio/test_repair_mesh.cpp
  meshio/test_decimate_mesh.cpp
  meshio/test_oriented_bounding_box.cpp
  meshio/test_make_rock.cpp
  meshio/test_units.cpp
  meshio/test_splitmix64.cpp
  meshio/test_save_mesh.cpp
  meshio/test_subdivide_mesh.cpp
  meshio/test_real_scans.cpp)
rockclump_test(test_shapefit
  shapefit/test_shape_class.cpp
  shapefit/test_shape_descriptors.cpp
  shapefit/test_default_rock_set.cpp
  shapefit/test_union_mesh.cpp
  shapefit/test_surface_objective.cpp
  shapefit/test_exp_nonpositive.cpp
  shapefit/surface_objective_baseline.cpp
  shapefit/test_fit_clump.cpp
  shapefit/test_clump_mass_models.cpp
  shapefit/test_column_integrals.cpp
  shapefit/test_body_frame.cpp
  shapefit/test_mesh_distance.cpp
  shapefit/test_init_spheres.cpp
  shapefit/test_optimise_spheres.cpp
  shapefit/test_clump_metrics.cpp
  shapefit/test_make_template.cpp
  shapefit/test_real_scan_fits.cpp)
# (the objective's exponential is internal to shapefit: tests/shapefit/test_exp_nonpositive.cpp)
target_include_directories(test_shapefit PRIVATE ${PROJECT_SOURCE_DIR}/shapefit/src)
# The same flags as the library's own copy (shapefit/CMakeLists.txt), so the bits can agree.
set_source_files_properties(shapefit/surface_objective_baseline.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-rounding-math;-ffp-contract=off")
rockclump_test(test_clumplib
  clumplib/test_sphere_sum_mass.cpp
  clumplib/test_atomic_write.cpp
  clumplib/test_is_special_file.cpp
  clumplib/test_library_io.cpp
  clumplib/test_centred_body.cpp
  clumplib/test_point_masses.cpp
  clumplib/test_export_library.cpp
  clumplib/test_povray_scene.cpp)
rockclump_test(test_tools COST 50
  tools/test_inspect_cli.cpp
  tools/test_fit_cli.cpp
  tools/test_simulate_cli.cpp
  tools/test_library_cli.cpp
  tools/test_export_engines.cpp
  tools/test_experiment_cli.cpp
  tools/test_run_cli.cpp
  tools/test_bad_inputs.cpp
  tools/test_write_failures.cpp)
rockclump_test(test_dem
  dem/test_normal_impact.cpp
  dem/test_sliding_and_rolling.cpp
  dem/test_rigid_rotation.cpp
  dem/test_settled_column.cpp
  dem/test_pair_pass.cpp
  dem/test_solver_errors.cpp
  dem/test_params.cpp
  dem/test_contact_law.cpp
  dem/test_wall_lists.cpp
  dem/test_tube_wall.cpp
  dem/test_tunnel_visibility.cpp
  dem/test_pile_angle.cpp
  dem/test_sample_packing.cpp
  dem/test_pour_order.cpp)
# (The packing sample is the experiments' own, in dem's private headers.)
target_include_directories(test_dem PRIVATE ${PROJECT_SOURCE_DIR}/dem/src)
rockclump_test(test_experiments COST 100 LONG LayeredBed dem/test_experiments.cpp ${PROJECT_SOURCE_DIR}/tools/src/json_params.cpp)
target_include_directories(test_experiments PRIVATE ${PROJECT_SOURCE_DIR}/tools/src)
target_compile_definitions(test_experiments PRIVATE ROCKCLUMP_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}")
rockclump_test(test_calibration COST 100 LONG HiddenEffect dem/test_calibration.cpp ${PROJECT_SOURCE_DIR}/tools/src/json_params.cpp
  ${PROJECT_SOURCE_DIR}/tools/src/measured_io.cpp ${PROJECT_SOURCE_DIR}/tools/src/library_builder.cpp
  ${PROJECT_SOURCE_DIR}/tools/src/calibration_jobs.cpp)
target_include_directories(test_calibration PRIVATE ${PROJECT_SOURCE_DIR}/tools/src
  ${PROJECT_SOURCE_DIR}/dem/src)
target_compile_definitions(test_calibration PRIVATE ROCKCLUMP_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}")
rockclump_test(test_layering test_layering.cpp)

# The fuzz target is built in its own clang build (ROCKCLUMP_FUZZ=ON), see tools/bootstrap.
if(ROCKCLUMP_FUZZ)
  add_executable(fuzz_load_mesh fuzz/fuzz_load_mesh.cpp)
  target_link_libraries(fuzz_load_mesh PRIVATE meshio)
  target_link_options(fuzz_load_mesh PRIVATE -fsanitize=fuzzer)
  add_executable(fuzz_read_json fuzz/fuzz_read_json.cpp ${PROJECT_SOURCE_DIR}/tools/src/json_params.cpp
    ${PROJECT_SOURCE_DIR}/tools/src/measured_io.cpp)
  target_include_directories(fuzz_read_json PRIVATE ${PROJECT_SOURCE_DIR}/tools/src)
  target_link_libraries(fuzz_read_json PRIVATE clumplib dem nlohmann_json::nlohmann_json TBB::tbb)
  target_link_options(fuzz_read_json PRIVATE -fsanitize=fuzzer)
endif()
