# Benchmarks: built with the project, never run by the tests. Each prints its figures beside the
# reference's or the reference engine's.
add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE meshio shapefit clumplib TBB::tbb)
# The closed-form test shapes (tests/support) serve the benchmark's simple shapes too.
target_include_directories(bench_fit PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_fit PRIVATE ROCKCLUMP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE dem clumplib TBB::tbb)
target_compile_definitions(bench_dem PRIVATE ROCKCLUMP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
add_executable(soak soak.cpp)
target_link_libraries(soak PRIVATE dem clumplib TBB::tbb)
add_executable(bench_volume_bound bench_volume_bound.cpp)
target_link_libraries(bench_volume_bound PRIVATE meshio shapefit clumplib TBB::tbb ${ROCKCLUMP_NLOPT})
target_include_directories(bench_volume_bound PRIVATE ${PROJECT_SOURCE_DIR}/tests)
find_package(Threads REQUIRED)
add_executable(core_round_trip core_round_trip.cpp)
target_link_libraries(core_round_trip PRIVATE Threads::Threads)
