// The microproperties and model choices of a virtual lab test (docs/experiments.md): particle
// density, mass model, spheres per clump, the contact law and the wall friction. tools/ reads
// the JSON into a Params dictionary; this validates it.
#pragma once
#include <string>

#include "clumplib/Clump.h"
#include "dem/contact/contact_law.h"
#include "dem/params.h"

namespace dem {

struct Properties {
  double particle_density_kg_m3 = 2610;
  clumplib::MassModelKind mass_model = clumplib::MassModelKind::mesh;
  int spheres_per_clump = 10;
  ContactLaw contact;  // particle-particle; walls use it with wall_friction
  double wall_friction = 0.85;
  double time_step_safety = 0.2;  // of the critical step
};

// Inputs: the properties dictionary. Output: validated properties. Throws DemError naming the
// key for a missing key, an unknown model or mass model, a negative friction or density, a
// non-integer or absurd sphere count, or a key nobody uses.
Properties read_properties(const Params& p);

}  // namespace dem
