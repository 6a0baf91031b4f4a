// What the calibration sources share: the response and parameter scales. Internal to dem.
#pragma once
#include <cmath>
#include <string>

#include "dem/calibrate.h"

namespace dem {

// Responses that scale (densities, stiffnesses, rates) are modelled in log, the rest as is.
inline bool log_response(const std::string& key) {
  auto ends = [&](const char* s) {
    const std::string t(s);
    return key.size() >= t.size() && key.compare(key.size() - t.size(), t.size(), t) == 0;
  };
  return ends("_kg_m3") || ends("_N_m") || ends("_kg_s");
}
inline double transform(const std::string& key, double y) {
  return log_response(key) ? std::log(std::max(y, 1e-300)) : y;
}
inline double untransform(const std::string& key, double t) {
  return log_response(key) ? std::exp(t) : t;
}
inline double coordinate(const FreeParameter& p, const Microproperties& m) {
  const double v = m.get(p.name);
  return p.log_scale ? std::log(std::max(v, 1e-300)) : v;
}
inline double from_coordinate(const FreeParameter& p, double u) {
  return p.log_scale ? std::exp(u) : u;
}
// Model family: runs of one family may share a surrogate.
inline bool same_family(const Microproperties& a, const Microproperties& b) {
  return a.mass_model == b.mass_model && a.normal == b.normal &&
         a.spheres_per_clump == b.spheres_per_clump;
}

}  // namespace dem
