#include "dem/measured.h"

#include <cmath>

namespace dem {

const Response* MeasuredData::find(const std::string& key) const {
  for (const Response& r : responses)
    if (r.key() == key) return &r;
  return nullptr;
}

std::vector<std::string> MeasuredData::experiments() const {
  std::vector<std::string> out;
  for (const std::string& e : experiment_names())
    for (const Response& r : responses)
      if (r.experiment == e) {
        out.push_back(e);
        break;
      }
  return out;
}

std::vector<std::string> measurable_responses() {
  return {"material.particle_density_kg_m3",
          "fill.bulk_density_kg_m3",
          "fill.porosity",
          "repose.angle_deg",
          "compression.bulk_stiffness_full_size_N_m",
          "compression.stiffening",
          "wall-friction.friction_coefficient",
          "roll-off.angle_deg",
          "roll-off.rolled_fraction",
          "roll-off.runout_time_s",
          "roll-off.drop_travel_m",
          "platen.stiffening",
          "platen.stiffness_N_m",
          "hopper.discharge_rate_0.15_m_kg_s",
          "hopper.discharge_rate_0.25_m_kg_s",
          "hopper.discharge_rate_0.40_m_kg_s"};
}

std::string implausible(const std::string& key, double v) {
  auto ends = [&key](const std::string& suffix) {
    return key.size() >= suffix.size() &&
           key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (!std::isfinite(v)) return "must be a finite number";
  if (ends("_kg_m3") && !(v >= 10 && v <= 30000))
    return "a density must be 10 to 30000 kg/m3 (check the unit)";
  if (ends("porosity") && !(v > 0 && v < 1)) return "a porosity must be between 0 and 1";
  if (ends("fraction") && !(v >= 0 && v <= 1)) return "a fraction must be 0 to 1";
  if (ends("_deg") && !(v > 0 && v < 90)) return "an angle must be between 0 and 90 degrees";
  if (ends("friction_coefficient") && !(v > 0 && v <= 10))
    return "a friction coefficient must be between 0 and 10";
  if ((ends("_N_m") || ends("_kg") || ends("_kg_s") || ends("_m") || ends("_time_s") ||
       ends("stiffening")) &&
      !(v > 0))
    return "must be positive";
  return "";
}

}  // namespace dem
