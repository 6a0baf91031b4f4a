// A clump library of 12 of the default rocks (three per class), built into the test build folder
// by the CLI and reused by later runs until the CLI is rebuilt (a changed fit makes other
// clumps, and a library kept from before would test the old ones). For the experiment and
// calibration tests.
#pragma once
#include <filesystem>
#include <string>

#include "clumplib/library_io.h"
#include "support/run.h"

namespace testshapes {

// Inputs: the library file to build or reuse, the sphere counts (e.g. "10,35,75").
inline clumplib::Library default_rock_library(const std::string& path, const std::string& counts) {
  namespace fs = std::filesystem;
  if (!fs::exists(path) || fs::last_write_time(ROCKCLUMP_EXE) > fs::last_write_time(path)) {
    std::string files;
    const std::string S = std::string(ROCKCLUMP_SOURCE_DIR) + "/scans/default/";
    for (const char* f :
         {"rock_01_equant", "rock_04_equant", "rock_07_equant", "rock_09_long", "rock_13_long",
          "rock_16_long", "rock_19_flat", "rock_24_flat", "rock_28_flat", "rock_31_intermediate",
          "rock_40_intermediate", "rock_48_intermediate"})
      files += " '" + S + f + ".stl'";
    run_rockclump("library build" + files + " -n " + counts + " -o '" + path + "'");
  }
  return clumplib::read_library(path);
}

}  // namespace testshapes
