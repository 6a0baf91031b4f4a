#include "clumplib/centred_body.h"

namespace clumplib {

CentredBody centred_body(const Clump& clump, MassModelKind kind) {
  const MassModel& m = clump.mass(kind);
  CentredBody b;
  b.mass_kg = m.mass_kg;
  b.inertia_kgm2 = 0.5 * (m.inertia_kgm2 + m.inertia_kgm2.transpose());
  b.spheres = clump.spheres;
  for (Sphere& s : b.spheres) s.centre_m -= m.centre_of_mass_m;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(b.inertia_kgm2);
  b.principal_moments_kgm2 = es.eigenvalues();
  b.principal_axes = es.eigenvectors();
  if (b.principal_axes.determinant() < 0) b.principal_axes.col(2) *= -1;
  return b;
}

}  // namespace clumplib
