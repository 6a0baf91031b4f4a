// Internal: the sub-model functions named in registry.cpp. Each is pure: geometry, coefficients
// (in the order its registry row declares them) and history in, force out.
#pragma once
#include "dem/contact/contact_law.h"

namespace dem::contact {

NormalOut normal_none(const ContactInput&, const double*);
NormalOut normal_linear(const ContactInput&, const double*);
NormalOut normal_hertz(const ContactInput&, const double*);
double damping_none(const ContactInput&, const NormalOut&, double, const double*);
double damping_viscous(const ContactInput&, const NormalOut&, double, const double*);
Eigen::Vector3d tangential_none(const ContactInput&, const NormalOut&, double, const double*,
                                double*);
Eigen::Vector3d tangential_linear(const ContactInput&, const NormalOut&, double, const double*,
                                  double*);
Eigen::Vector3d tangential_mindlin(const ContactInput&, const NormalOut&, double, const double*,
                                   double*);
Eigen::Vector3d rolling_none(const ContactInput&, const NormalOut&, double, const double*, double*);
Eigen::Vector3d rolling_epsd2(const ContactInput&, const NormalOut&, double, const double*,
                              double*);

// Shared by the tangential springs: the accumulated displacement, turned into today's tangent
// plane (keeping its length), plus this step's slip; Coulomb-limited force.
Eigen::Vector3d shear_spring(const ContactInput& in, double ks_N_m, double shear_damping_ratio,
                             double normal_force_N, double* history);

}  // namespace dem::contact
