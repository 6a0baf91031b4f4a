// Length units of scan files. Scanners write millimetres, so that is the default at the edge;
// inside the program everything is metres.
#pragma once
#include <string>

namespace meshio {

enum class Unit { mm, cm, m };

// Inputs: name "mm", "cm" or "m". Output: the unit. Throws MeshError for anything else.
Unit parse_unit(const std::string& name);
// Output: metres per file unit (1e-3, 1e-2, 1).
double metres_per_unit(Unit unit);
// Output: "mm", "cm" or "m".
std::string unit_name(Unit unit);

}  // namespace meshio
