# tools: the rockclump CLI. Parses, calls the libraries, prints.
add_executable(rockclump
  src/main.cpp
  src/cmd_inspect.cpp
  src/cmd_make_rocks.cpp
  src/cmd_fit.cpp
  src/cmd_simulate.cpp
  src/cmd_library.cpp
  src/cmd_experiment.cpp
  src/cmd_sweep.cpp
  src/cmd_study.cpp
  src/experiment_jobs.cpp
  src/library_builder.cpp
  src/cmd_run.cpp
  src/report.cpp
  src/json_params.cpp
  src/measured_io.cpp
  src/cmd_measure.cpp
  src/cmd_calibrate.cpp
  src/cmd_diagnose.cpp
  src/pictures.cpp
  src/calibration_jobs.cpp
  src/run_cache.cpp
  src/run_folder.cpp)
target_include_directories(rockclump PRIVATE src)
target_link_libraries(rockclump PRIVATE meshio shapefit clumplib dem TBB::tbb nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(rockclump PRIVATE ROCKCLUMP_DEFAULT_SCANS="${PROJECT_SOURCE_DIR}/scans/default"
  ROCKCLUMP_DEFAULT_MEASURED="${PROJECT_SOURCE_DIR}/scans/study/measured.json")
