#include "meshio/units.h"

#include "meshio/mesh_error.h"

namespace meshio {

namespace {
struct UnitRow {
  Unit unit;
  const char* name;
  double metres;
};
// The inch is 25.4 mm exactly (the international yard and pound agreement, 1959).
constexpr UnitRow kUnits[] = {{Unit::um, "um", 1e-6},
                              {Unit::mm, "mm", 1e-3},
                              {Unit::cm, "cm", 1e-2},
                              {Unit::m, "m", 1.0},
                              {Unit::in, "in", 0.0254}};
}  // namespace

Unit parse_unit(const std::string& name) {
  for (const UnitRow& r : kUnits)
    if (name == r.name) return r.unit;
  throw MeshError("unit '" + name + "' is not understood", "use um, mm, cm, m or in");
}

double metres_per_unit(Unit unit) {
  for (const UnitRow& r : kUnits)
    if (r.unit == unit) return r.metres;
  return 1.0;
}

std::string unit_name(Unit unit) {
  for (const UnitRow& r : kUnits)
    if (r.unit == unit) return r.name;
  return "m";
}

}  // namespace meshio
