// Fitting many scans into a library, in parallel with progress: shared by `library build` and
// `run`. Orchestration only: the geometry is shapefit's.
#pragma once
#include <string>
#include <vector>

#include "clumplib/Library.h"
#include "clumplib/export_library.h"
#include "meshio/units.h"

namespace rockclump_cli {

// Folders are searched for mesh files (sorted); files are taken as given.
std::vector<std::string> expand_scan_paths(const std::vector<std::string>& paths);

// Fits every file; errors[i] is empty for a file that went into the library, else its message.
clumplib::Library build_library(const std::vector<std::string>& files, meshio::Unit unit,
                                const std::vector<int>& Ns, double density_kg_m3,
                                std::vector<std::string>& errors);

// The scan behind each template, for the VTK export's rock surfaces; a scan that cannot be read
// from its recorded path is skipped with a note on stderr (the spheres alone are still useful).
void attach_meshes(const clumplib::Library& L, clumplib::ExportOptions& opt);

// Every export of the main job into dir/<target>_n<N>: LIGGGHTS, LAMMPS, Yade and PFC3D at
// N = 10 (the study's choice) and VTK at every N of the library, mass model `mesh`. An export
// that cannot be made is reported on stderr and in the returned list; the others are written.
std::vector<std::string> write_exports(const clumplib::Library& L, const std::string& dir);

}  // namespace rockclump_cli
