#include "dem/measured.h"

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
          "hopper.discharge_rate_0.15_m_kg_s",
          "hopper.discharge_rate_0.25_m_kg_s",
          "hopper.discharge_rate_0.40_m_kg_s"};
}

}  // namespace dem
