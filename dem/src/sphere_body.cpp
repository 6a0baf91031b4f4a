#include "dem/sphere_body.h"

#include "clumplib/sphere_sum_mass.h"
#include "dem/dem_error.h"

namespace dem {

BodySpec sphere_body(const std::vector<clumplib::Sphere>& spheres, double rho,
                     const Eigen::Vector3d& position_m) {
  if (!(rho > 0)) throw DemError("a body's density must be positive", "rock is about 2600 kg/m3");
  BodySpec b;
  b.spheres = spheres;
  b.mass = clumplib::sphere_sum_mass(spheres, rho);
  b.position_m = position_m;
  return b;
}

}  // namespace dem
