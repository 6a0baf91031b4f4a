// Particle-wall friction (Coetzee & Nel 2014, sec. 3.5): rock particles glued to a plate rest on
// a coated steel plate that is tilted slowly; mu = tan(theta) at the onset of sliding. Here nine
// clumps (drawn from the library by the seed), their lowest points level as if pressed onto the
// plate before the glue set, form one rigid body on a plane wall of the given wall friction;
// gravity is turned instead of the plane. A fast tilt (10 deg/s) finds the onset roughly, then
// the run goes back to 4 degrees before it and tilts at 1 deg/s.
#include <cmath>
#include <random>

#include "dem/dem_error.h"
#include "lab.h"

namespace dem::lab {

ExperimentResult wall_friction(const clumplib::Library& lib, const Properties& props,
                               const ExperimentOptions& o, uint64_t seed) {
  std::vector<const clumplib::TemplateClump*> pool;
  for (const auto& t : lib.templates)
    if (const auto* c = t.with_spheres(props.spheres_per_clump)) pool.push_back(c);
  mean_clump_volume_m3(lib, props);  // the error when there are none
  std::mt19937_64 rng(seed);
  const double rho_scale = props.particle_density_kg_m3 / lib.particle_density_kg_m3;
  // The glued body: clumps on a 3 x 3 grid, each with its lowest point at z = 0.
  BodySpec body;
  double pitch = 0, rmean = 0;
  std::vector<const clumplib::TemplateClump*> pick;
  for (int k = 0; k < 9; ++k) pick.push_back(pool[rng() % pool.size()]);
  for (const auto* c : pick)
    for (const auto& sp : c->clump.spheres)
      pitch = std::max(pitch, 2.2 * (sp.centre_m.norm() + sp.radius_m));
  double M = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  std::vector<std::pair<Eigen::Vector3d, const clumplib::MassModel*>> parts;
  int count = 0;
  for (int k = 0; k < 9; ++k) {
    const auto& c = *pick[k];
    double low = INFINITY;
    for (const auto& sp : c.clump.spheres) low = std::min(low, sp.centre_m.z() - sp.radius_m);
    const Eigen::Vector3d shift(pitch * (k % 3), pitch * (k / 3), -low);
    for (auto sp : c.clump.spheres) {
      sp.centre_m += shift;
      body.spheres.push_back(sp);
      rmean += sp.radius_m, ++count;
    }
    const clumplib::MassModel& mm = c.clump.mass(props.mass_model);
    M += rho_scale * mm.mass_kg;
    first += rho_scale * mm.mass_kg * (mm.centre_of_mass_m + shift);
    parts.push_back({shift, &mm});
  }
  rmean /= count;
  const Eigen::Vector3d com = first / M;
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (const auto& [shift, mm] : parts) {
    const double m = rho_scale * mm->mass_kg;
    const Eigen::Vector3d d = mm->centre_of_mass_m + shift - com;
    I += rho_scale * mm->inertia_kgm2 +
         m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  body.mass.mass_kg = M;
  body.mass.centre_of_mass_m = com;
  body.mass.inertia_kgm2 = I;
  // Resting just on the plate: the lowest points at a hundredth of a radius above it.
  body.position_m = Eigen::Vector3d(0, 0, 0.01 * rmean);
  Run run(props);
  World& w = run.world;
  add_plane(w, "steel plate", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
            props.wall_friction);
  const int b = w.add_body(body);
  const double g = 9.81;
  w.set_gravity(Eigen::Vector3d(0, 0, -g));
  w.run_until(0.3);  // settle on the plate
  // Turns gravity from theta0 at the given rate until the body has slid a tenth of a sphere
  // radius; returns that angle. states, when given, gets the state at every degree.
  auto tilt = [&](double theta0, double rate_deg_s, double t0,
                  std::vector<std::pair<double, World::State>>* states) {
    const double x0 = w.bodies()[b].x.x();
    double next_save = theta0;
    while (true) {
      const double theta = theta0 + rate_deg_s * M_PI / 180 * (w.time_s() - t0);
      if (theta > 80 * M_PI / 180)
        throw DemError("the glued clumps did not slide up to 80 degrees",
                       "the wall friction is too high for this test");
      w.set_gravity(g * Eigen::Vector3d(std::sin(theta), 0, -std::cos(theta)));
      if (states && theta >= next_save) {
        states->push_back({theta, w.save_state()});
        next_save += M_PI / 180;
      }
      w.advance(10);
      if (w.bodies()[b].x.x() - x0 > 0.1 * rmean) return theta;
    }
  };
  std::vector<std::pair<double, World::State>> states;
  const double rough = tilt(0, 10, w.time_s(), &states);
  // Back to 4 degrees before the rough onset, then slowly.
  size_t back = 0;
  for (size_t i = 0; i < states.size(); ++i)
    if (states[i].first <= rough - 4 * M_PI / 180) back = i;
  const double theta_back = states.empty() ? 0 : states[back].first;
  if (!states.empty()) w.load_state(states[back].second);
  const double onset = tilt(theta_back, 1, w.time_s(), nullptr);
  ExperimentResult r;
  r.scalars = {{"angle_deg", onset * 180 / M_PI},
               {"friction_coefficient", std::tan(onset)},
               {"rough_angle_deg", rough * 180 / M_PI}};
  r.clumps = 9;
  snapshot(run, o, "wall_friction_seed" + std::to_string(seed));
  r.simulated_s = w.time_s();
  r.sphere_steps = w.steps() * static_cast<int64_t>(w.sphere_count());
  return r;
}

}  // namespace dem::lab
