// Platen (ours, not the study's): single clumps pressed between two flat steel platens, the
// load-displacement curve of one particle, as single-grain compression rigs measure it
// (Cavarretta, Coop & O'Sullivan 2010, Geotechnique 60(6), 413-423). It tells the contact law
// apart where the bed's compression curve cannot at reduced size: a clump's few contacts carry
// the load in series, so with linear springs its stiffness stays put as the load grows, while
// Hertzian contacts (F ~ delta^3/2, stiffness ~ F^1/3) stiffen by 4^(1/3) = 1.59 between loads
// four times apart. The bed's curve mixes that with rearrangements and scatters by several times
// its value at 40 clumps (docs/calibration.md).
//
// Each clump (every template equally often, orientations drawn by the seed) is dropped onto the
// lower platen and settles; the upper platen comes down at 2 mm/s (quasi-static: a clump's
// period on its contacts, 2 pi sqrt(m / k), is 0.6 to 4 ms for the test rocks at kn 0.3 to
// 1 MN/m, a loading takes about a hundred) to 160 times the clump's weight, goes back to 2
// weights (seating it: what a clump does to find its footing happens once), and comes down
// again. On the second loading the platen's travel is read where the force crosses
// 10, 40 and 160 weights. Reported: `stiffening`, the secant stiffness over the upper pair of
// loads over that of the lower (geometric mean over the clumps), and `stiffness_N_m`, the
// secant stiffness from 10 to 160 weights (geometric mean). Both platens have the wall friction.
#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/dem_error.h"
#include "dem/insert_clumps.h"
#include "lab.h"

namespace dem::lab {

namespace {
constexpr double kSpeed_m_s = 0.002;
constexpr double kSeat = 2, kLoads[3] = {10, 40, 160};  // in clump weights

// A plane wall moving along z: its height now (a wall's motion counts from time 0).
double height(const World& w, int id) {
  const Wall& p = w.walls()[id];
  return p.point_m.z() + p.motion.velocity_m_s.z() * w.time_s();
}

// Moves it at velocity v_z from where it is now.
void set_velocity(World& w, int id, double v_z) {
  const double z = height(w, id);
  Wall& p = w.walls()[id];
  p.motion.velocity_m_s = Eigen::Vector3d(0, 0, v_z);
  p.point_m.z() = z - v_z * w.time_s();
}
}  // namespace

ExperimentResult platen(const clumplib::Library& lib, const Properties& props,
                        const ExperimentOptions& /*every template, whatever the size*/,
                        uint64_t seed) {
  std::vector<int> usable;
  for (size_t i = 0; i < lib.templates.size(); ++i)
    if (lib.templates[i].with_spheres(props.spheres_per_clump)) usable.push_back(int(i));
  mean_clump_volume_m3(lib, props);  // the error when there are none
  const int each = std::max(1, (12 + int(usable.size()) - 1) / int(usable.size()));
  std::vector<double> log_stiffening, log_stiffness;
  double simulated_s = 0;
  int64_t sphere_steps = 0;
  int lost = 0;
  Curve curve{"load_displacement", {"clump", "load_N", "displacement_m"}, {}};
  for (int k = 0; k < each * int(usable.size()); ++k) {
    const int t = usable[k % usable.size()];
    const auto& tc = *lib.templates[t].with_spheres(props.spheres_per_clump);
    const double reach = bounding_radius_m(tc, props.mass_model);
    double rmean = 0;
    for (const auto& s : tc.clump.spheres) rmean += s.radius_m / tc.clump.spheres.size();
    Run run(props);
    World& w = run.world;
    add_plane(w, "lower platen", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
              props.wall_friction);
    InsertSpec s;
    s.spheres_per_clump = props.spheres_per_clump;
    s.mass_model = props.mass_model;
    s.count = 1;
    s.region_min_m = Eigen::Vector3d(-1.1 * reach, -1.1 * reach, 0.01 * rmean);
    s.region_max_m = Eigen::Vector3d(1.1 * reach, 1.1 * reach, 2.3 * reach);
    s.seed = seed * 1000003 + 7919 * k;
    s.density_scale = props.particle_density_kg_m3 / lib.particle_density_kg_m3;
    s.templates = {t};
    run.bodies = insert_clumps(w, lib, s);
    settle(run, 1.0, 0.001);
    const int b = run.bodies.at(0);
    const double weight_N = std::abs(w.gravity().z()) * w.bodies()[b].mass_kg;
    const int id =
        add_plane(w, "upper platen", Eigen::Vector3d(0, 0, surface_height_m(w) + 0.02 * rmean),
                  -Eigen::Vector3d::UnitZ(), props.wall_friction);
    set_velocity(w, id, -kSpeed_m_s);
    // Runs until the force passes `target` going the way the platen moves; returns the platen's
    // height there (interpolated between samples), or NaN if the clump got away (the platen
    // travelled a sphere radius without reaching the load, or went back as far).
    const double limit = rmean;
    auto until = [&](double target_N, bool loading) {
      const double z_start = height(w, id);
      double z_prev = z_start, f_prev = w.walls()[id].force_N.z();
      while (std::abs(height(w, id) - z_start) < limit) {
        w.advance(5);
        const double z = height(w, id), f = w.walls()[id].force_N.z();
        if (loading ? f >= target_N : f <= target_N)
          return f == f_prev ? z : z_prev + (z - z_prev) * (target_N - f_prev) / (f - f_prev);
        z_prev = z, f_prev = f;
      }
      return std::numeric_limits<double>::quiet_NaN();
    };
    double d[3];
    bool ok = std::isfinite(until(kLoads[2] * weight_N, true));
    set_velocity(w, id, kSpeed_m_s);
    ok = ok && std::isfinite(until(kSeat * weight_N, false));
    set_velocity(w, id, -kSpeed_m_s);
    for (int j = 0; j < 3 && ok; ++j) {
      d[j] = until(kLoads[j] * weight_N, true);
      ok = std::isfinite(d[j]);
    }
    simulated_s += w.time_s();
    sphere_steps += w.steps() * static_cast<int64_t>(w.sphere_count());
    if (!ok || !(d[0] > d[1] && d[1] > d[2])) {
      ++lost;
      continue;
    }
    const double f[3] = {kLoads[0] * weight_N, kLoads[1] * weight_N, kLoads[2] * weight_N};
    for (int j = 0; j < 3; ++j) curve.rows.push_back({double(k), f[j], d[0] - d[j]});
    const double k_lo = (f[1] - f[0]) / (d[0] - d[1]), k_hi = (f[2] - f[1]) / (d[1] - d[2]);
    log_stiffening.push_back(std::log(k_hi / k_lo));
    log_stiffness.push_back(std::log((f[2] - f[0]) / (d[0] - d[2])));
  }
  if (log_stiffening.empty())
    throw DemError("no clump stayed between the platens up to 160 times its weight",
                   "the wall friction may be too low to hold a clump under load");
  ExperimentResult r;
  r.scalars = {{"stiffening", std::exp(mean(log_stiffening))},
               {"stiffness_N_m", std::exp(mean(log_stiffness))},
               {"clumps", double(log_stiffening.size())},
               {"clumps_lost", double(lost)}};
  r.curves.push_back(curve);
  r.clumps = int(log_stiffening.size());
  r.simulated_s = simulated_s;
  r.sphere_steps = sphere_steps;
  return r;
}

}  // namespace dem::lab
