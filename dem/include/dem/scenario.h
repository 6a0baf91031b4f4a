// A simulation scenario read from a parameter dictionary (see docs/scenario.md): the world, how
// long to run and what to write.
#pragma once
#include <memory>
#include <string>

#include "dem/params.h"
#include "dem/world.h"

namespace dem {

struct OutputSettings {
  double interval_s = 1e-3;          // rows of bodies.csv
  double vtk_interval_s = 0;         // 0: no VTK snapshots
  double checkpoint_interval_s = 0;  // 0: one checkpoint per 10 % of the duration
};

struct Scenario {
  std::unique_ptr<World> world;
  double duration_s = 0;
  OutputSettings output;
};

// Inputs: the scenario dictionary. Output: the scenario, its world started (time step chosen and
// checked). Throws DemError naming the key for unknown keys, wrong types, non-physical values
// (negative stiffness, density or radius), a body behind a plane wall or outside a cylinder, or a
// time step above critical.
Scenario build_scenario(const Params& p);

}  // namespace dem
