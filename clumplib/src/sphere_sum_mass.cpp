#include "clumplib/sphere_sum_mass.h"

#include <cmath>

namespace clumplib {

MassModel sphere_sum_mass(const std::vector<Sphere>& spheres, double density_kg_m3) {
  MassModel m;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (const Sphere& s : spheres) {
    const double mi = density_kg_m3 * 4.0 / 3.0 * M_PI * std::pow(s.radius_m, 3);
    m.mass_kg += mi;
    first += mi * s.centre_m;
  }
  if (!(m.mass_kg > 0)) return m;
  m.centre_of_mass_m = first / m.mass_kg;
  for (const Sphere& s : spheres) {
    const double mi = density_kg_m3 * 4.0 / 3.0 * M_PI * std::pow(s.radius_m, 3);
    const Eigen::Vector3d d = s.centre_m - m.centre_of_mass_m;
    m.inertia_kgm2 += 0.4 * mi * s.radius_m * s.radius_m * Eigen::Matrix3d::Identity() +
                      mi * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return m;
}

}  // namespace clumplib
