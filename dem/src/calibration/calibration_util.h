// What the calibration sources share: the response and parameter scales. Internal to dem.
#pragma once
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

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
// What mu_r is calibrated to, in order of preference: the run-out first, as it is the roll-off
// result whose noise is smallest against what mu_r changes (4 % against about 50 % from mu_r 0
// to 0.45 at 40 clumps) and a started clump's roll depends on nothing but its shape and mu_r;
// the onset angle when it is all the data has.
inline const std::vector<std::string>& rolling_fit_keys() {
  static const std::vector<std::string> keys = {"roll-off.runout_time_s", "roll-off.angle_deg"};
  return keys;
}
// The first of these keys that the data holds, or null.
inline const std::string* first_measured(const std::vector<std::string>& keys,
                                         const MeasuredData& d) {
  for (const std::string& k : keys)
    if (d.find(k)) return &k;
  return nullptr;
}
// Model family: the same mass model, contact law and clumps (an extension of another family
// borrows the baseline's slopes instead of sharing its runs).
inline bool same_family(const Microproperties& a, const Microproperties& b) {
  return a.mass_model == b.mass_model && a.normal == b.normal &&
         a.spheres_per_clump == b.spheres_per_clump;
}
// A run is a sample of a model's surrogate when it is of the model's family and agrees with it
// on every microproperty the model holds fixed: the surrogate is a function of the free ones
// alone. (A run of the rolling extension, mu_r > 0, is not a sample of a model without rolling
// resistance; taken as one, its roll-off results read as slopes in the other parameters, and
// the model's predictions as far less certain than they are.) Stiffness: kn for a linear
// contact, E for a Hertzian one; the other does not act.
inline bool same_model(const Microproperties& a, const Microproperties& b,
                       const std::vector<std::string>& free) {
  if (!same_family(a, b)) return false;
  for (const std::string& n : microproperty_names()) {
    if (std::find(free.begin(), free.end(), n) != free.end()) continue;
    if (n == (a.normal == "linear" ? "youngs_modulus_Pa" : "kn_N_m")) continue;
    if (a.get(n) != b.get(n)) return false;
  }
  return true;
}

}  // namespace dem
