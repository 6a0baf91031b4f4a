#include "clumplib/Clump.h"

#include <stdexcept>

namespace clumplib {

std::string mass_model_name(MassModelKind k) {
  switch (k) {
    case MassModelKind::uncorrected:
      return "uncorrected";
    case MassModelKind::union_:
      return "union";
    case MassModelKind::mesh:
      return "mesh";
  }
  return "mesh";
}

MassModelKind parse_mass_model(const std::string& name) {
  for (MassModelKind k : kMassModelKinds)
    if (mass_model_name(k) == name) return k;
  throw std::invalid_argument("unknown mass model '" + name + "' (use uncorrected, union or mesh)");
}

}  // namespace clumplib
