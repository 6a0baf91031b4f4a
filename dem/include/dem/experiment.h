// The reference study's lab tests as virtual experiments (Coetzee & Nel 2014, sec. 3 and 4):
// each builds its container from walls, pours clumps from a library with the given properties,
// runs the test's procedure and measures what the lab measured. docs/experiments.md has the
// procedures, sizes and measurement methods.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "clumplib/Library.h"
#include "dem/params.h"
#include "dem/properties.h"

namespace dem {

struct ExperimentOptions {
  int particles = 0;  // about this many clumps (the container scaled to hold them); 0: full size
  int seeds = 1;      // repeats with insertion seeds seed, seed + 1, ...
  uint64_t seed = 1;
  std::string out_dir;  // curves (CSV) and VTK snapshots go here; empty: nothing written
  // An experiment's own settings (the tunnel's bed, method, axis, ...), by name; a setting the
  // experiment does not take is an error before anything runs.
  Params settings{"--set"};
  std::function<void(const std::string& what)> progress;
};

// A table of numbers, e.g. a load-displacement curve.
struct Curve {
  std::string name;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

struct ExperimentResult {
  std::string experiment;
  // In the order measured; with several seeds each x is the mean and x_spread its standard
  // deviation over the seeds.
  std::vector<std::pair<std::string, double>> scalars;
  std::vector<Curve> curves;  // of the first seed
  int clumps = 0;             // of the first seed
  double simulated_s = 0, wall_s = 0;
  int64_t sphere_steps = 0;
  double scalar(const std::string& name) const;  // throws DemError when absent
};

// Inputs: experiment name (fill, repose, compression, wall-friction, hopper, roll-off, platen,
// tunnel), library, properties, options. Output: the measured result. Throws DemError for an
// unknown name, a library without clumps of properties.spheres_per_clump spheres or without
// templates, or a run that blows up.
ExperimentResult run_experiment(const std::string& name, const clumplib::Library& lib,
                                const Properties& props, const ExperimentOptions& options);

// Checks an experiment's name and its settings (run_experiment does so before running); throws
// DemError naming the setting (or the name) that is wrong.
void check_experiment_settings(const std::string& name, const Params& settings);

// The experiments run_experiment knows, in the study's order.
std::vector<std::string> experiment_names();

}  // namespace dem
