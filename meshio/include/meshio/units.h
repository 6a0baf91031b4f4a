// Length units of scan files. Scanners write millimetres, so that is the default at the edge;
// inside the program everything is metres. Micrometres are for X-ray micro-CT scans of sand and
// other grains, inches for scanners set to imperial units.
#pragma once
#include <string>

namespace meshio {

enum class Unit { um, mm, cm, m, in };

// Inputs: name "um", "mm", "cm", "m" or "in". Output: the unit. Throws MeshError for anything
// else.
Unit parse_unit(const std::string& name);
// Output: metres per file unit (1e-6, 1e-3, 1e-2, 1, 0.0254).
double metres_per_unit(Unit unit);
// Output: "um", "mm", "cm", "m" or "in".
std::string unit_name(Unit unit);

}  // namespace meshio
