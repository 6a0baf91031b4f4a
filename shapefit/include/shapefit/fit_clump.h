// Fit an N-sphere clump to a scanned rock: body frame, start, optimisation, metrics, mass models.
#pragma once
#include <cstdint>

#include "clumplib/Clump.h"
#include "meshio/Mesh.h"
#include "shapefit/init_spheres.h"
#include "shapefit/optimise_spheres.h"

namespace shapefit {

struct FitOptions {
  int spheres = 10;  // 1 to kMaxSpheres
  InitOptions init;
  OptimiseOptions optimise;
  bool optimise_spheres = true;  // false: the start alone (to compare against)
  double density_kg_m3 = 2610;   // the study's measured particle density
  double volume_rel_tol = 1e-3;
  // The distance-transform start's grid voxel, and the depth centres are kept inside by, as a
  // fraction of the longest dim.
  double distance_voxel_fraction = 1.0 / 50.0;
};
constexpr int kMaxSpheres = 1000;

struct FitReport {
  clumplib::Clump clump;  // body frame, with the transform back to the scan
  double objective_start_m2 = 0, objective_end_m2 = 0;
  double seconds = 0;  // the whole fit; and its parts:
  double seconds_start = 0, seconds_optimise = 0, seconds_metrics = 0, seconds_mass = 0;
  int evaluations = 0;  // objective evaluations of the optimiser
};

// Inputs: mesh in scan coordinates (closed, outward, m); options. Output: the clump. Throws
//   std::invalid_argument for N outside [1, kMaxSpheres] or a density that is not positive.
FitReport fit_clump(const meshio::Mesh& scan_mesh, const FitOptions& options);

// Adds spheres (N grows by a quarter each step, from options.spheres) until missing + excess
// volume is below tolerance_pct, or N reaches kMaxSpheres (then the best found is returned and
// `met` is false).
struct ToleranceReport {
  FitReport fit;
  bool met = false;
};
ToleranceReport fit_clump_to_tolerance(const meshio::Mesh& scan_mesh, double tolerance_pct,
                                       FitOptions options);

// Spheres of a body-frame clump in scan coordinates.
std::vector<clumplib::Sphere> spheres_in_scan_frame(const clumplib::Clump& clump);

}  // namespace shapefit
