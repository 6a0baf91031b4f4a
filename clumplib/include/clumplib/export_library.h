// Exports of a clump library to the DEM codes people use: LIGGGHTS, LAMMPS, Yade, PFC3D, and
// VTK for ParaView. Each export is a folder of ready-to-include files plus an example input that
// pours the clumps; every template carries its mass model's mass, centre of mass and full
// inertia tensor explicitly, because each engine's own default gets overlapping spheres wrong
// (LIGGGHTS 3.8.0's Monte Carlo yz term, Yade's and LAMMPS's sums of member masses).
// The size and shape distribution is the library's sample: every template is drawn with the
// same count probability 1/T, so classes appear in their sample fractions (Table 1).
#pragma once
#include <Eigen/Dense>
#include <array>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "clumplib/Library.h"

namespace clumplib {

enum class ExportTarget { liggghts, lammps, yade, pfc3d, vtk };
std::string export_target_name(ExportTarget t);
// Throws std::invalid_argument for another name.
ExportTarget parse_export_target(const std::string& name);

// The contact law written into the example inputs: the reference study's final calibrated
// linear model (Coetzee & Nel 2014, Table 2) unless given.
struct DeckContact {
  double kn_N_m = 6.2e5, ks_N_m = 6.2e5;
  double friction = 0.9, wall_friction = 0.85;
  double damping_ratio = 0.23;  // critical damping ratio beta of the normal dashpot
};

// A triangle mesh in the scan's own frame, for the VTK export.
struct SourceMesh {
  std::vector<Eigen::Vector3d> vertices_m;
  std::vector<std::array<int, 3>> triangles;
};

// The most clumps an example pour takes: PFC3D's pour names each clump on a line of its own, so
// a pour of 1e9 clumps would be a file of some 116 GB (1e6 made 116 MB; 1e9 ran until stopped).
constexpr int kMaxExamplePour = 1000000;

struct ExportOptions {
  int spheres = 10;  // which N of the library
  MassModelKind mass_model = MassModelKind::mesh;
  DeckContact contact;
  int pour_count = 100;                      // clumps the example input pours (1..kMaxExamplePour)
  std::map<std::string, SourceMesh> meshes;  // by template name; VTK only, optional
};

struct ExportedFile {
  std::string name;  // relative to the export folder
  std::string bytes;
};

class ExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Inputs: library, target, options. Output: the files of the export (not yet written).
// Throws ExportError naming the template when the library has no clump with options.spheres
// spheres for it, or when its mass model cannot be represented in the target (LAMMPS and Yade
// need the centre of mass inside the hull of the sphere centres).
std::vector<ExportedFile> export_library(const Library& lib, ExportTarget target,
                                         const ExportOptions& options);

// Writes each file atomically into folder dir (created if missing). Throws WriteError
// (clumplib/atomic_write.h) naming the folder or file that could not be written.
void write_export(const std::string& dir, const std::vector<ExportedFile>& files);

}  // namespace clumplib
