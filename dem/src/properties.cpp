#include "dem/properties.h"

#include <cmath>

#include "clumplib/Library.h"
#include "dem/contact/contact_law.h"
#include "dem/dem_error.h"

namespace dem {

Properties read_properties(const Params& p) {
  Properties out;
  out.particle_density_kg_m3 = p.number("particle_density_kg_m3");
  if (!(out.particle_density_kg_m3 > 0) || !std::isfinite(out.particle_density_kg_m3))
    throw DemError(p.where_of("particle_density_kg_m3") + ": must be positive",
                   "the study measured 2610 kg/m3");
  if (!clumplib::particle_density_in_range(out.particle_density_kg_m3))
    throw DemError(p.where_of("particle_density_kg_m3") + ": must be " +
                       std::string(clumplib::kParticleDensityRange),
                   "check the unit (kg/m3); the study measured 2610");
  const std::string mm = p.text("mass_model");
  try {
    out.mass_model = clumplib::parse_mass_model(mm);
  } catch (const std::invalid_argument&) {
    throw DemError(p.where_of("mass_model") + ": unknown mass model '" + mm + "'",
                   "one of: uncorrected, union, mesh");
  }
  const double n = p.number("spheres_per_clump");
  if (!(n >= 1 && n <= 1000) || n != std::floor(n))
    throw DemError(p.where_of("spheres_per_clump") + ": must be a whole number from 1 to 1000",
                   "the study used 10");
  out.spheres_per_clump = static_cast<int>(n);
  if (!p.is_dict("contact"))
    throw DemError(p.where() + ": missing 'contact'",
                   "e.g. \"contact\": {\"normal\": \"linear\", \"kn_N_m\": 6.2e5, ...}");
  out.contact = ContactLaw::from_params(p.dict("contact"));
  if (!p.is_dict("wall"))
    throw DemError(p.where() + ": missing 'wall'", "e.g. \"wall\": {\"friction\": 0.85}");
  const Params& w = p.dict("wall");
  out.wall_friction = w.number("friction");
  if (!(out.wall_friction >= 0) || !std::isfinite(out.wall_friction))
    throw DemError(w.where_of("friction") + ": wall friction must not be negative", "use 0 to 2");
  if (out.wall_friction > kMaxFriction)
    throw DemError(w.where_of("friction") + ": wall friction above 10 is not plausible",
                   "use 0 to 2");
  out.time_step_safety = p.number("time_step_safety", 0.2);
  // Below 0.01 a lab test takes over twenty times the steps of the default for no accuracy a
  // linear or Hertzian contact resolves (at 1e-9 a five-clump wall-friction test printed nothing
  // past its first line in a minute).
  if (!(out.time_step_safety >= 0.01 && out.time_step_safety <= 1))
    throw DemError(p.where_of("time_step_safety") + ": must be from 0.01 to 1",
                   "0.2 is the default");
  p.reject_unused("docs/experiments.md");
  return out;
}

}  // namespace dem
