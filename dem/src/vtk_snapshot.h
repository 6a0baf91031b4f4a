// The spheres of a world as a legacy VTK polydata file (points with radius_m and body), written
// atomically: run_scenario's snapshots and the experiments' share it. Internal to dem.
#pragma once
#include <string>

#include "dem/world.h"

namespace dem {

// Inputs: path, world, a title line; active_only leaves out the spheres of removed bodies.
void write_vtk(const std::string& path, const World& w, const std::string& title, bool active_only);

// The triangle walls present now, in their current pose, as a legacy VTK polydata file of
// triangles (planes and cylinders are left out), written atomically.
void write_walls_vtk(const std::string& path, const World& w, const std::string& title);

}  // namespace dem
