// Small worlds for the solver's closed-form tests.
#pragma once
#include "dem/params.h"
#include "dem/sphere_body.h"
#include "dem/world.h"

namespace testdem {

// A contact dictionary from key/value pairs (numbers or model names).
inline dem::Params contact(
    std::initializer_list<std::pair<const char*, std::variant<double, const char*>>> kv) {
  dem::Params p("test: /contact");
  for (const auto& [k, v] : kv) {
    dem::ParamValue pv;
    pv.where = std::string("test: /contact/") + k;
    if (std::holds_alternative<double>(v))
      pv.value = std::get<double>(v);
    else
      pv.value = std::string(std::get<const char*>(v));
    p.set(k, pv);
  }
  return p;
}

inline dem::Wall floor_plane(double friction = 0.5, double z = 0) {
  dem::Wall w;
  w.kind = dem::Wall::Kind::plane;
  w.point_m = Eigen::Vector3d(0, 0, z);
  w.normal = Eigen::Vector3d::UnitZ();
  w.friction = friction;
  w.name = "floor";
  return w;
}

inline dem::WorldSettings settings(double dt, Eigen::Vector3d g = Eigen::Vector3d(0, 0, -9.81)) {
  dem::WorldSettings s;
  s.time_step_s = dt;
  s.gravity_m_s2 = g;
  return s;
}

// The mixed bodies of the bit-for-bit tests: a lone 5 mm sphere, or (`clump`) three overlapping
// spheres, two of 4 mm at -+offset along x and one of 3 mm at (0, offset, 1 mm).
inline std::vector<clumplib::Sphere> sphere_or_clump(bool clump, double offset_m) {
  if (!clump) return {{Eigen::Vector3d::Zero(), 0.005}};
  return {{Eigen::Vector3d(-offset_m, 0, 0), 0.004},
          {Eigen::Vector3d(offset_m, 0, 0), 0.004},
          {Eigen::Vector3d(0, offset_m, 0.001), 0.003}};
}

inline double sphere_mass(double r, double rho) { return rho * 4.0 / 3.0 * M_PI * r * r * r; }

}  // namespace testdem
