// Internal (included by models.h): the normal sub-models, inline so that each combination of
// sub-models compiles into one contact kernel (registry.cpp).
#pragma once
#include <cmath>

#include "dem/contact/contact_law.h"

namespace dem::contact {

inline NormalOut normal_none(const ContactInput&, const double*) { return {}; }

// PFC3D's linear contact (Coetzee & Nel 2014, sec. 2): F_n = kn overlap.
inline NormalOut normal_linear(const ContactInput& in, const double* c) {
  return {c[0] * in.overlap_m, c[0]};
}

// Hertz (1882) for two spheres of one material: F = 4/3 E* sqrt(R*) d^1.5 with
// E* = E / (2 (1 - nu^2)); the tangent stiffness dF/dd = 2 E* sqrt(R* d).
inline NormalOut normal_hertz(const ContactInput& in, const double* c) {
  const double E_star = c[0] / (2.0 * (1.0 - c[1] * c[1]));
  const double a = std::sqrt(in.radius_eff_m * in.overlap_m);  // contact radius
  return {4.0 / 3.0 * E_star * a * in.overlap_m, 2.0 * E_star * a};
}

}  // namespace dem::contact
