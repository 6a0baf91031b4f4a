// Optimise all centres and radii of a clump against the mesh surface with NLopt (L-BFGS with the
// analytic gradient of surface_objective), annealing the soft-min towards the exact min.
#pragma once
#include <vector>

#include "clumplib/Clump.h"
#include "meshio/Mesh.h"
#include "shapefit/mesh_distance.h"

namespace shapefit {

struct OptimiseOptions {
  int max_evaluations_per_round = 400;
  // Soft-min sharpness per round, in units of 1 / (equivalent diameter): sharper each round.
  std::vector<double> sharpness_rounds = {20, 80, 320, 1280};
  double min_radius_fraction = 0.01;  // radii kept >= this x the longest dim (positive)
  double outside_penalty = 100.0;     // weight of the centres-inside penalty
};

struct OptimiseResult {
  std::vector<clumplib::Sphere> spheres;
  double objective_start_m2 = 0;  // exact-min objective of the start
  double objective_end_m2 = 0;    // and of the result: never above the start
  int evaluations = 0;
};

// Inputs: mesh (closed, m) and its distance field; start spheres; options. Output: optimised
// spheres with
//   centres inside the mesh and radii positive; if the optimised clump scores worse on the exact
//   objective than the start, the start is returned.
OptimiseResult optimise_spheres(const meshio::Mesh& mesh, const MeshDistance& distance,
                                const std::vector<clumplib::Sphere>& start,
                                const OptimiseOptions& options = {});

}  // namespace shapefit
