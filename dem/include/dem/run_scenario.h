// Run a scenario to its end, writing OUT/bodies.csv, VTK snapshots, checkpoints and
// OUT/summary.json; or resume one from a checkpoint.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "dem/scenario.h"

namespace dem {

struct RunOptions {
  std::string out_dir;
  uint64_t scenario_fingerprint = 0;  // of the scenario file: a checkpoint of another is refused
  std::string resume_checkpoint;      // empty: a fresh run
  std::function<void(double t_s, double duration_s)> progress;
};

struct RunSummary {
  int64_t steps = 0;  // steps of the whole run (including those before a resume)
  int64_t steps_this_process = 0;
  double wall_seconds = 0;  // of this process
  double sphere_steps_per_second = 0;
  double time_step_s = 0;
  int64_t resumed_from_step = -1;
};

// Output files (see docs/scenario.md): bodies.csv with the header
// time_s,body,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,qw,qx,qy,qz (centre of
// mass and the body's own frame orientation, world frame), vtk/spheres_NNNNNN.vtk,
// checkpoint.bin (the latest; atomic), summary.json. Throws DemError for unwritable outputs or
// a checkpoint that does not belong to the scenario.
RunSummary run_scenario(Scenario& scenario, const RunOptions& options);

}  // namespace dem
