#include <cmath>

#include "models.h"

namespace dem::contact {

double damping_none(const ContactInput&, const NormalOut&, double, const double*) { return 0.0; }

// Viscous dashpot set by a critical damping ratio beta: c = 2 beta sqrt(m* k), the damping that
// gives the linear oscillator of stiffness k and mass m* a damping ratio beta (PFC3D's normal and
// shear dashpots). For Hertz, k is the tangent stiffness, so beta is a local ratio.
double damping_viscous(const ContactInput& in, const NormalOut& n, double approach_speed,
                       const double* c) {
  return 2.0 * c[0] * std::sqrt(in.mass_eff_kg * n.stiffness_N_m) * approach_speed;
}

}  // namespace dem::contact
