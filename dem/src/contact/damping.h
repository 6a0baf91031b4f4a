// Internal (included by models.h): the damping sub-models, inline so that each combination of
// sub-models compiles into one contact kernel (registry.cpp).
#pragma once
#include <cmath>

#include "dem/contact/contact_law.h"

namespace dem::contact {

inline double damping_none(const ContactInput&, const NormalOut&, double, const double*) {
  return 0.0;
}

// Viscous dashpot set by a critical damping ratio beta: c = 2 beta sqrt(m* k), the damping that
// gives the linear oscillator of stiffness k and mass m* a damping ratio beta (PFC3D's normal and
// shear dashpots). For Hertz, k is the tangent stiffness, so beta is a local ratio.
inline double damping_viscous(const ContactInput& in, const NormalOut& n, double approach_speed,
                              const double* c) {
  return 2.0 * c[0] * std::sqrt(in.mass_eff_kg * n.stiffness_N_m) * approach_speed;
}

}  // namespace dem::contact
