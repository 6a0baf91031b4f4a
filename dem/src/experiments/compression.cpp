// Confined compression (Coetzee & Nel 2014, sec. 3.4): the steel cylinder (590 mm across,
// 370 mm high) filled level, a lid on the surface loaded in 10 kg steps to 50 kg and unloaded in
// 10 kg steps, three cycles; bulk stiffness = the mean slope of load against lid displacement of
// the loading branches of cycles 2 and 3. The loads are the weights on the lid (the lever's
// ratio is not given: 1 unless --set lever_ratio=R); in a reduced sample they are scaled with the
// lid's area so the stress is the study's. The lid is a plane moved by a servo until the force of
// the particles on it equals the load (quasi-static: the lab waited for the dial gauge to settle).
#include <cmath>

#include "dem/dem_error.h"
#include "lab.h"

namespace dem::lab {

namespace {
constexpr double kRadius_m = 0.295, kHeight_m = 0.37;
constexpr double kStepLoad_N = 10 * 9.81;

// The lever between the weights and the lid (the study does not give it): the force on the lid
// is the weights' times this.
double lever_ratio(const Params& settings) {
  const double r = settings.number("lever_ratio", 1.0);
  if (!(r >= 0.1 && r <= 100))
    throw DemError(settings.where_of("lever_ratio") + ": must be between 0.1 and 100",
                   "the force on the lid over the weights' (1: no lever)");
  return r;
}
}  // namespace

void check_compression_settings(const Params& settings) { lever_ratio(settings); }

ExperimentResult compression(const clumplib::Library& lib, const Properties& props,
                             const ExperimentOptions& o, uint64_t seed) {
  Run run(props);
  World& w = run.world;
  const double v = mean_clump_volume_m3(lib, props);
  const int full = static_cast<int>(std::ceil(M_PI * kRadius_m * kRadius_m * kHeight_m * 0.5 / v));
  const double s = scale_for(o.particles, full);
  const double R = kRadius_m * s, H = kHeight_m * s;
  const int at_rim = o.particles > 0 ? o.particles : full;
  add_plane(w, "floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), props.wall_friction);
  Wall cyl;
  cyl.kind = Wall::Kind::cylinder;
  cyl.name = "cylinder";
  cyl.point_m = Eigen::Vector3d::Zero();
  cyl.normal = Eigen::Vector3d::UnitZ();
  cyl.radius_m = R;
  cyl.axial_min_m = 0;
  cyl.axial_max_m = 4 * H;
  cyl.friction = props.wall_friction;
  w.add_wall(cyl);
  const double a = R / std::sqrt(2.0);  // the square inside the cylinder
  pour(run, lib, props, static_cast<int>(std::ceil(1.3 * at_rim)), Eigen::Vector3d(-a, -a, 1.6 * H),
       Eigen::Vector3d(a, a, 3.8 * H), seed, at_rim);
  if (o.progress) o.progress("pouring " + std::to_string(run.bodies.size()) + " clumps");
  settle(run, 2.5 + 2.0 * std::sqrt(s), 0.02);
  strike_off(run, H);
  settle(run, 0.2, 0.02);
  double top = 0, rmean = 0;
  for (size_t k = 0; k < w.sphere_count(); ++k)
    if (w.body_active(w.sphere_body(k))) {
      top = std::max(top, w.sphere_position(k).z() + w.sphere_radius(k));
      rmean += w.sphere_radius(k) / w.sphere_count();
    }
  const int lid_id = add_plane(w, "lid", Eigen::Vector3d(0, 0, top), -Eigen::Vector3d::UnitZ(),
                               props.wall_friction);

  // The servo: move the lid by a fraction of the force error over the stiffness the lid feels,
  // estimated from its own last moves (secant, smoothed, kept between one contact's kn and that
  // of every sphere under the lid), at most a twentieth of a sphere radius per adjustment.
  const double area = M_PI * R * R;
  const double kn = props.contact.stiffness_estimate_N_m(rmean / 2, 1e-3 * rmean);
  const double k_min = 0.5 * kn, k_max = kn * area / (M_PI * rmean * rmean);
  double k_est = 10 * kn;
  const double scale_load = lever_ratio(o.settings) * (R * R) / (kRadius_m * kRadius_m);
  const double preload = 0.05 * kStepLoad_N * scale_load;
  auto hold = [&](double target) {
    int calm = 0;
    const double t_end = w.time_s() + 0.4;
    double f_prev = NAN, dz_prev = 0, err_prev = 0;
    while (w.time_s() < t_end) {
      w.advance(20);
      const double f = w.walls()[lid_id].force_N.z();
      if (std::isfinite(f_prev) && std::abs(dz_prev) > 1e-3 * rmean * 0.05) {
        const double k_obs = (f - f_prev) / dz_prev;  // a move down (dz > 0) raises the force
        if (k_obs > 0) k_est = std::clamp(0.7 * k_est + 0.3 * k_obs, k_min, k_max);
      }
      const double err = target - f;
      // Moves too small for a secant (a loose bed under a lid that assumed a stiff one) must
      // not stall the servo: an error that keeps its sign and does not halve means the bed is
      // softer than the estimate.
      if (err * err_prev > 0 && std::abs(err) > 0.5 * std::abs(err_prev))
        k_est = std::max(k_min, 0.7 * k_est);
      err_prev = err;
      const double dz = std::clamp(0.5 * err / k_est, -0.05 * rmean, 0.05 * rmean);
      w.walls()[lid_id].point_m.z() -= dz;
      f_prev = f, dz_prev = dz;
      calm = std::abs(err) < 0.02 * std::max(target, kStepLoad_N * scale_load) ? calm + 1 : 0;
      if (calm >= 10) return f;
    }
    return w.walls()[lid_id].force_N.z();
  };
  hold(preload);
  const double z0 = w.walls()[lid_id].point_m.z();
  Curve curve{"load_displacement", {"cycle", "loading", "load_N", "displacement_m"}, {}};
  std::vector<double> slopes, stiffening;
  for (int cycle = 1; cycle <= 3; ++cycle) {
    std::vector<double> x, y;
    for (int k = 1; k <= 5; ++k) {
      const double f = hold(k * kStepLoad_N * scale_load);
      const double d = z0 - w.walls()[lid_id].point_m.z();
      curve.rows.push_back({double(cycle), 1, f, d});
      x.push_back(d), y.push_back(f);
    }
    for (int k = 4; k >= 0; --k) {
      const double f = hold(k > 0 ? k * kStepLoad_N * scale_load : preload);
      curve.rows.push_back({double(cycle), 0, f, z0 - w.walls()[lid_id].point_m.z()});
    }
    if (o.progress) o.progress("cycle " + std::to_string(cycle));
    if (cycle >= 2) {
      slopes.push_back(line_fit(x, y).first);
      // The curve's shape: secant stiffness over the upper loads (30 to 50 kg) over that of
      // the lower (10 to 30 kg). Linear contacts give about 1 (the packing stiffens a little as
      // contacts are recruited); Hertzian contacts, whose stiffness grows as F^(1/3), about
      // (40/20)^(1/3) = 1.26.
      stiffening.push_back(((y[4] - y[2]) / (x[4] - x[2])) / ((y[2] - y[0]) / (x[2] - x[0])));
    }
  }
  ExperimentResult r;
  const double K = mean(slopes);
  r.scalars = {{"bulk_stiffness_N_m", K},
               {"bulk_stiffness_full_size_N_m", K / s},
               {"stiffening", mean(stiffening)},
               {"max_displacement_m", curve.rows[4][3]},
               {"lever_ratio", lever_ratio(o.settings)},
               {"cylinder_radius_m", R},
               {"cylinder_height_m", H}};
  r.curves.push_back(curve);
  int n = 0;
  for (int b : run.bodies) n += w.body_active(b);
  r.clumps = n;
  snapshot(run, o, "compression_seed" + std::to_string(seed));
  r.simulated_s = w.time_s();
  r.sphere_steps = w.steps() * static_cast<int64_t>(w.sphere_count());
  return r;
}

}  // namespace dem::lab
