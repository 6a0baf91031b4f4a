// Internal (included by models.h): the rolling sub-models, inline so that each combination of
// sub-models compiles into one contact kernel (registry.cpp).
#pragma once
#include <cmath>

#include "dem/contact/contact_law.h"

namespace dem::contact {

inline Eigen::Vector3d rolling_none(const ContactInput&, const NormalOut&, double, const double*,
                                    double*) {
  return Eigen::Vector3d::Zero();
}

// EPSD2 rolling resistance (the elastic-plastic spring of Iwashita & Oda 1998 without dashpot, as
// LIGGGHTS' rolling_friction epsd2; Ai et al. 2011, Powder Technol. 206, model type C):
// kr = 2.25 kn mu_r^2 R*^2; the torque grows by -kr times the relative rolling rotation and is
// capped at mu_r R* F_n, where the contact rolls plastically.
inline Eigen::Vector3d rolling_epsd2(const ContactInput& in, const NormalOut& n, double fn,
                                     const double* c, double* h) {
  Eigen::Map<Eigen::Vector3d> M(h);
  const double mu_r = c[0];
  if (mu_r <= 0) return Eigen::Vector3d::Zero();
  const double R = in.radius_eff_m;
  const double kr = 2.25 * n.stiffness_N_m * mu_r * mu_r * R * R;
  // Only rolling (rotation about tangent axes) is resisted, not twisting about the normal.
  const Eigen::Vector3d wr = in.w_rel - in.w_rel.dot(in.normal) * in.normal;
  M -= M.dot(in.normal) * in.normal;
  M -= kr * wr * in.dt_s;
  const double limit = mu_r * R * std::max(fn, 0.0);
  const double m = M.norm();
  if (m > limit) M *= limit / m;
  return M;
}

}  // namespace dem::contact
