#include "meshio/units.h"

#include "meshio/mesh_error.h"

namespace meshio {

Unit parse_unit(const std::string& name) {
  if (name == "mm") return Unit::mm;
  if (name == "cm") return Unit::cm;
  if (name == "m") return Unit::m;
  throw MeshError("unit '" + name + "' is not understood", "use mm, cm or m");
}

double metres_per_unit(Unit unit) {
  switch (unit) {
    case Unit::mm:
      return 1e-3;
    case Unit::cm:
      return 1e-2;
    case Unit::m:
      return 1.0;
  }
  return 1.0;
}

std::string unit_name(Unit unit) {
  switch (unit) {
    case Unit::mm:
      return "mm";
    case Unit::cm:
      return "cm";
    case Unit::m:
      return "m";
  }
  return "m";
}

}  // namespace meshio
