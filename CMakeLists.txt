cmake_minimum_required(VERSION 3.22)
project(rockclump VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the fits and the DEM are numerically heavy.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ROCKCLUMP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROCKCLUMP_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(ROCKCLUMP_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra)
if(ROCKCLUMP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ROCKCLUMP_FUZZ)
  # Instrument everything for coverage-guided fuzzing; fuzz targets link -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
# NLopt, for shapefit's clump fit and dem's calibration. Debian's libnlopt-cxx-dev installs its
# own NLoptConfig beside the C one: take the C++ build.
find_package(NLopt REQUIRED CONFIG PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx NO_DEFAULT_PATH)
if(TARGET NLopt::nlopt_cxx)
  set(ROCKCLUMP_NLOPT NLopt::nlopt_cxx)
else()
  set(ROCKCLUMP_NLOPT NLopt::nlopt)
endif()
# OpenVDB ships its CMake module in a folder of its own.
list(APPEND CMAKE_MODULE_PATH /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB)

add_subdirectory(clumplib)
add_subdirectory(meshio)
add_subdirectory(shapefit)
add_subdirectory(dem)
add_subdirectory(tools)
add_subdirectory(bench)

if(ROCKCLUMP_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
