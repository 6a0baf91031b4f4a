// Roll-off (ours, not the study's): single clumps resting apart on a rubber-faced plate that is
// tilted slowly; each clump's onset angle is where it starts to move. The rubber (friction 1.0,
// a property of the rig, not of the rock) keeps clumps from sliding below 45 degrees, so they
// tip over an edge of their resting face: at an angle set by their shape and, when the model has
// it, by the rolling resistance at their contacts. Neither the particle friction (no two clumps
// touch) nor the wall friction plays a part. It tells rolling resistance from particle friction,
// which both raise the angle of repose and which the study's tests cannot tell apart
// (docs/calibration.md).
//
// The clumps are dropped in a row across the slope (so that a moving clump does not run into
// another), settle, and gravity is turned at 20 deg/s from 10 to 60 degrees (a tipping clump
// responds within sqrt(r/g), about 0.04 s, so the lag is under a degree). A clump has started
// when its centre of mass has moved a third of its size; one still at rest at 60 degrees counts
// as 60 (a censored value). Reported: the mean onset angle and the fraction that started by
// rolling (turned more than 20 degrees by then).
#include <algorithm>
#include <cmath>

#include "dem/dem_error.h"
#include "dem/insert_clumps.h"
#include "lab.h"

namespace dem::lab {

namespace {
constexpr double kStart_deg = 10, kEnd_deg = 60, kRate_deg_s = 20;
constexpr double kRubberFriction = 1.0;
}  // namespace

ExperimentResult roll_off(const clumplib::Library& lib, const Properties& props,
                          const ExperimentOptions& o, uint64_t seed) {
  // Every template equally often (the sample's make-up is then the same for every seed; only
  // the orientations are drawn), about half as many clumps as the other tests hold.
  double size = 0;  // the largest clump's bounding diameter
  std::vector<int> usable;
  for (size_t i = 0; i < lib.templates.size(); ++i)
    if (const auto* c = lib.templates[i].with_spheres(props.spheres_per_clump)) {
      usable.push_back(static_cast<int>(i));
      for (const auto& s : c->clump.spheres)
        size = std::max(size, 2 * (s.centre_m.norm() + s.radius_m));
    }
  mean_clump_volume_m3(lib, props);  // the error when there are none
  const int wanted = o.particles > 0 ? std::clamp(o.particles / 2, 12, 48) : 48;
  const int each =
      std::max(1, (wanted + static_cast<int>(usable.size()) - 1) / static_cast<int>(usable.size()));
  std::vector<int> order;
  for (int k = 0; k < each; ++k) order.insert(order.end(), usable.begin(), usable.end());
  const int n = static_cast<int>(order.size());
  Run run(props);
  World& w = run.world;
  add_plane(w, "rubber plate", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), kRubberFriction);
  InsertSpec s;
  s.spheres_per_clump = props.spheres_per_clump;
  s.mass_model = props.mass_model;
  s.count = n;
  s.region_min_m = Eigen::Vector3d(-1.0 * size, 0, 0.02 * size);
  s.region_max_m = Eigen::Vector3d(1.0 * size, 3.0 * n * size, 1.5 * size);
  s.seed = seed;
  s.density_scale = props.particle_density_kg_m3 / lib.particle_density_kg_m3;
  s.templates = order;
  std::vector<int> tmpl;
  run.bodies = insert_clumps(w, lib, s, &tmpl);
  settle(run, 2.0, 0.002);
  std::vector<Eigen::Vector3d> x0;
  std::vector<Eigen::Quaterniond> q0;
  std::vector<double> reach;
  for (int b : run.bodies) {
    x0.push_back(w.bodies()[b].x);
    q0.push_back(w.bodies()[b].q);
    reach.push_back(w.bounding_radius_m(b) * 2.0 / 3.0);
  }
  std::vector<double> onset(run.bodies.size(), kEnd_deg);
  std::vector<char> rolled(run.bodies.size(), 0);
  size_t moving = 0;
  const double g = std::abs(w.gravity().z()), t0 = w.time_s();
  double theta_deg = kStart_deg;
  while (theta_deg < kEnd_deg && moving < run.bodies.size()) {
    theta_deg = kStart_deg + kRate_deg_s * (w.time_s() - t0);
    const double th = theta_deg * M_PI / 180;
    w.set_gravity(g * Eigen::Vector3d(std::sin(th), 0, -std::cos(th)));
    w.advance(20);
    for (size_t k = 0; k < run.bodies.size(); ++k) {
      const int b = run.bodies[k];
      if (!w.body_active(b)) continue;
      const Body& B = w.bodies()[b];
      if ((B.x - x0[k]).norm() < reach[k]) continue;
      onset[k] = theta_deg;
      rolled[k] = B.q.angularDistance(q0[k]) > 20 * M_PI / 180;
      w.remove_body(b);  // done: keeps it from running into the others
      ++moving;
    }
  }
  double rolled_fraction = 0;
  for (char r : rolled) rolled_fraction += r;
  rolled_fraction /= std::max<size_t>(1, rolled.size());
  ExperimentResult r;
  r.scalars = {{"angle_deg", mean(onset)},
               {"angle_spread_deg", stdev(onset)},
               {"rolled_fraction", rolled_fraction},
               {"clumps", static_cast<double>(run.bodies.size())}};
  r.clumps = static_cast<int>(run.bodies.size());
  r.simulated_s = w.time_s();
  r.sphere_steps = w.steps() * static_cast<int64_t>(w.sphere_count());
  return r;
}

}  // namespace dem::lab
