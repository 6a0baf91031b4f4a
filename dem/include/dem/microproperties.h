// The microproperties calibration varies and the model choices it may switch (docs/calibration.md),
// as one plain struct with named access, and its translation into validated Properties.
#pragma once
#include <string>
#include <vector>

#include "dem/properties.h"

namespace dem {

struct Microproperties {
  std::string mass_model = "uncorrected";  // uncorrected, union or mesh (clumplib)
  std::string normal = "linear";           // linear (kn, ks = kn) or hertz_mindlin (E, nu)
  int spheres_per_clump = 10;
  double particle_density_kg_m3 = 2610;
  double kn_N_m = 1.72e6;          // linear normal spring; the shear spring ks equals it
  double youngs_modulus_Pa = 3e9;  // Hertz-Mindlin
  double poisson_ratio = 0.25;
  double friction = 0.73;  // particle-particle Coulomb coefficient
  double damping_ratio = 0.05;
  double rolling_friction = 0;  // EPSD2 coefficient mu_r; 0: no rolling resistance
  double wall_friction = 0.62;

  // Inputs: a name from microproperty_names(). Output: that value. Throws DemError otherwise.
  double get(const std::string& name) const;
  void set(const std::string& name, double value);
};

// particle_density_kg_m3, kn_N_m, youngs_modulus_Pa, friction, damping_ratio, rolling_friction,
// wall_friction.
std::vector<std::string> microproperty_names();

// Inputs: microproperties. Output: the properties the experiments take. Throws DemError for
// values read_properties rejects.
Properties to_properties(const Microproperties& m);

}  // namespace dem
