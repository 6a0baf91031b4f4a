// Internal (included by models.h): the tangential sub-models, inline so that each combination of
// sub-models compiles into one contact kernel (registry.cpp).
#pragma once
#include <cmath>

#include "dem/contact/contact_law.h"

namespace dem::contact {

inline Eigen::Vector3d tangential_none(const ContactInput&, const NormalOut&, double, const double*,
                                       double*) {
  return Eigen::Vector3d::Zero();
}

// Shared by the tangential springs: the accumulated displacement, turned into today's tangent
// plane (keeping its length), plus this step's slip; Coulomb-limited force. (Inlined into each
// tangential model; the models themselves are left to the compiler: forced into the contact
// batch's loop too, the dense bed ran 4 to 8 % slower, docs/dem.md.)
[[gnu::always_inline]] inline Eigen::Vector3d shear_spring(const ContactInput& in, double ks,
                                                           double beta_s, double fn, double* h) {
  Eigen::Map<Eigen::Vector3d> xi(h);
  // Turn the stored displacement into the current tangent plane, keeping its length (the
  // contact plane rotates with the bodies; LIGGGHTS and LAMMPS do the same).
  // The plane turns by about 1e-4 rad a step, so the part taken out, p = xi . n, is tiny:
  // |xi - p n|^2 = |xi|^2 (1 - t) with t = p^2 / |xi|^2, and the factor that restores the length,
  // (1 - t)^(-1/2) = 1 + t/2 + 3 t^2 / 8 + O(t^3), is exact to rounding for t < 1e-6 (the next
  // term is below 1e-18). That keeps a square root off the contact's critical path.
  const double len_sq = xi.squaredNorm();
  const double p = xi.dot(in.normal);
  xi -= p * in.normal;
  if (p * p < 1e-6 * len_sq) {
    const double t = p * p / len_sq;
    xi *= 1 + t * (0.5 + 0.375 * t);
  } else {
    const double len2_sq = xi.squaredNorm();
    if (len2_sq > 0) xi *= std::sqrt(len_sq / len2_sq);
  }
  const Eigen::Vector3d vt = in.v_rel - in.v_rel.dot(in.normal) * in.normal;
  xi += vt * in.dt_s;
  const double ct = beta_s > 0 ? 2.0 * beta_s * std::sqrt(in.mass_eff_kg * ks) : 0.0;
  Eigen::Vector3d ft = -ks * xi - ct * vt;
  const double limit = in.friction * std::max(fn, 0.0);
  const double f_sq = ft.squaredNorm();
  if (f_sq > limit * limit) {
    // Sliding: the force sits on the Coulomb limit and the spring holds what that force needs.
    ft *= f_sq > 0 ? limit / std::sqrt(f_sq) : 0.0;
    xi = -ft / ks;
  }
  return ft;
}

// Linear shear spring with history (PFC3D): ks on the accumulated tangential displacement, a
// shear dashpot of ratio shear_damping_ratio (by default the contact's damping_ratio), Coulomb.
inline Eigen::Vector3d tangential_linear(const ContactInput& in, const NormalOut&, double fn,
                                         const double* c, double* h) {
  return shear_spring(in, c[0], c[1], fn, h);
}

// Mindlin (1949) no-slip tangential stiffness kt = 8 G* sqrt(R* d), G = E / (2 (1 + nu)),
// G* = G / (2 (2 - nu)) for one material; Coulomb limit.
inline Eigen::Vector3d tangential_mindlin(const ContactInput& in, const NormalOut&, double fn,
                                          const double* c, double* h) {
  const double G = c[0] / (2.0 * (1.0 + c[1]));
  const double G_star = G / (2.0 * (2.0 - c[1]));
  const double kt = 8.0 * G_star * std::sqrt(in.radius_eff_m * in.overlap_m);
  return shear_spring(in, kt, c[2], fn, h);
}

}  // namespace dem::contact
