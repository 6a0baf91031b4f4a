// Bulk density (Coetzee & Nel 2014, sec. 3.2): clumps poured into the 300 mm box from above,
// settled, the surface struck off level with the rim; bulk density and porosity of the box, and
// of a central region away from the walls (the wall effect: particles pack looser at a wall).
#include <cmath>

#include "lab.h"

namespace dem::lab {

namespace {
constexpr double kBoxSide_m = 0.3;
constexpr double kSolidFraction = 0.5;  // to size the pour: poured rock is about half solid
}  // namespace

// Shared with repose: the box, filled level to its rim. Returns the side length.
double fill_box(Run& run, const clumplib::Library& lib, const Properties& props,
                const ExperimentOptions& o, uint64_t seed) {
  const double v = mean_clump_volume_m3(lib, props);
  const int full = static_cast<int>(std::ceil(std::pow(kBoxSide_m, 3) * kSolidFraction / v));
  const double s = scale_for(o.particles, full);
  const double L = kBoxSide_m * s;
  const int at_rim = o.particles > 0 ? o.particles : full;
  // 30 % more than the box holds, poured in waves from a region above the rim; the side walls
  // reach above that region.
  add_box(run.world, L, L, 3.2 * L, props.wall_friction);
  pour(run, lib, props, static_cast<int>(std::ceil(1.3 * at_rim)), Eigen::Vector3d(0, 0, 1.6 * L),
       Eigen::Vector3d(L, L, 3.0 * L), seed, at_rim);
  if (o.progress)
    o.progress("poured " + std::to_string(run.bodies.size()) +
               " clumps by t = " + std::to_string(run.world.time_s()) + " s");
  settle(run, 2.0 + 2.0 * std::sqrt(s), 0.02);
  if (o.progress) o.progress("settled at t = " + std::to_string(run.world.time_s()) + " s");
  strike_off(run, L);
  settle(run, 0.2, 0.02);
  return L;
}

int measure_fill(const Run& run, double L, const std::string& prefix, ExperimentResult& r) {
  double mass = 0, solid = 0;
  int n = 0;
  for (size_t i = 0; i < run.bodies.size(); ++i)
    if (run.world.body_active(run.bodies[i]))
      mass += run.world.bodies()[run.bodies[i]].mass_kg, solid += run.union_volume_m3[i], ++n;
  const double V = L * L * L;
  const double top = surface_height_m(run.world);
  const Packing c = sample_packing(run, Eigen::Vector3d(0.25, 0.25, 0.25) * L,
                                   Eigen::Vector3d(0.75, 0.75, 0.75) * L);
  for (const auto& [k, v] : std::vector<std::pair<std::string, double>>{
           {"bulk_density_kg_m3", mass / V},
           {"porosity", 1 - solid / V},
           {"bulk_density_central_kg_m3", c.bulk_density_kg_m3},
           {"porosity_central", 1 - c.solid_fraction},
           {"box_side_m", L},
           {"surface_height_m", top},
           {"clumps_in_box", n}})
    r.scalars.push_back({prefix + k, v});
  Curve profile{prefix + "density_profile", {"z_m", "bulk_density_kg_m3", "porosity"}, {}};
  for (int k = 0; k < 10; ++k) {
    const Packing p = sample_packing(run, Eigen::Vector3d(0, 0, k * L / 10),
                                     Eigen::Vector3d(L, L, (k + 1) * L / 10), 32);
    profile.rows.push_back({(k + 0.5) * L / 10, p.bulk_density_kg_m3, 1 - p.solid_fraction});
  }
  r.curves.push_back(profile);
  return n;
}

ExperimentResult fill(const clumplib::Library& lib, const Properties& props,
                      const ExperimentOptions& o, uint64_t seed) {
  Run run(props);
  const double L = fill_box(run, lib, props, o, seed);
  ExperimentResult r;
  const int n = measure_fill(run, L, "", r);
  r.clumps = n;
  snapshot(run, o, "fill_seed" + std::to_string(seed));
  r.simulated_s = run.world.time_s();
  r.sphere_steps = run.world.steps() * static_cast<int64_t>(run.world.sphere_count());
  return r;
}

}  // namespace dem::lab
