// Fitting many scans into a library, in parallel with progress: shared by `library build` and
// `run`. Orchestration only: the geometry is shapefit's.
#pragma once
#include <string>
#include <vector>

#include "clumplib/Library.h"
#include "meshio/units.h"

namespace rockclump_cli {

// Folders are searched for mesh files (sorted); files are taken as given.
std::vector<std::string> expand_scan_paths(const std::vector<std::string>& paths);

// Fits every file; errors[i] is empty for a file that went into the library, else its message.
clumplib::Library build_library(const std::vector<std::string>& files, meshio::Unit unit,
                                const std::vector<int>& Ns, double density_kg_m3,
                                std::vector<std::string>& errors);

}  // namespace rockclump_cli
