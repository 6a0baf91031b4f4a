// Roll-off (ours, not the study's): single clumps on a rubber-faced plate (friction 1.0, a
// property of the rig, not of the rock), each in a lane of its own. Three results, each set by
// the clumps' shape and, when the model has it, by the rolling resistance at their contacts;
// neither the particle friction (no two clumps touch) nor the wall friction plays a part. It
// tells rolling resistance from particle friction, which both raise the angle of repose and
// which the study's tests cannot tell apart (docs/calibration.md).
//
// 1. The drop: each clump falls onto the level plate and is left for a second; the mean
//    distance it went across the plate. Without rolling resistance a clump that lands on an
//    end can roll away like a log; rolling resistance stops it.
// 2. The onset: laid at rest, the plate tilted (gravity turned at 20 deg/s from 10 to 60
//    degrees; a tipping clump responds within sqrt(r/g), about 0.04 s, so the lag is under a
//    degree). The rubber keeps clumps from sliding below 45 degrees, so they tip over an edge
//    of their resting face or roll off a rounded one. A clump has started when its centre of
//    mass has moved a third of its size; one still at rest at 60 degrees counts as 60 (a
//    censored value). Also reported: the fraction that started by rolling (turned more than 20
//    degrees by then).
// 3. The run-out: how long a started clump takes from its onset to having moved two of its
//    sizes (the plate still tilting, then held at 60 degrees for at most a second; a clump still
//    on its way then counts with the time it has had). The onset is a threshold, the torque a
//    resting face can hold; the run-out is what rolling costs once it goes: EPSD2 takes up to
//    mu_r R Fn of torque at every contact that rolls. Measured in a lab by video.
// The onset calibrates mu_r (diagnose); the drop and the run-out test it on what it did not see.
#include <algorithm>
#include <cmath>

#include "dem/dem_error.h"
#include "dem/insert_clumps.h"
#include "lab.h"

namespace dem::lab {

namespace {
constexpr double kStart_deg = 10, kEnd_deg = 60, kRate_deg_s = 20;
constexpr double kRubberFriction = 1.0;
constexpr double kRunout_sizes = 2, kRunoutWait_s = 1.0;
constexpr double kLane_sizes = 8, kDrop_s = 1.0;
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
  // Each clump in a lane of its own, 1.5 sizes wide (room for the largest) and 8 sizes apart, so
  // that none meets another as it rolls after its drop or down the plate (placed anywhere, two
  // could land side by side).
  InsertSpec s;
  s.spheres_per_clump = props.spheres_per_clump;
  s.mass_model = props.mass_model;
  s.count = 1;
  s.density_scale = props.particle_density_kg_m3 / lib.particle_density_kg_m3;
  for (int k = 0; k < n; ++k) {
    s.region_min_m = Eigen::Vector3d(-1.0 * size, kLane_sizes * k * size, 0.02 * size);
    s.region_max_m = Eigen::Vector3d(1.0 * size, (kLane_sizes * k + 1.5) * size, 1.5 * size);
    s.seed = seed * 1000003 + k;
    s.templates = {order[k]};
    for (int b : insert_clumps(w, lib, s)) run.bodies.push_back(b);
  }
  // The drop: each clump falls onto the level plate (at most 1.5 sizes) and goes where it goes
  // for a second. Without rolling resistance a clump that lands on an end can roll off like a log
  // (the farthest of 24 went 0.3 to 0.6 m in 2 s); rolling resistance stops it. The mean distance
  // it has gone across the plate is the drop's result.
  std::vector<Eigen::Vector2d> dropped;
  for (int b : run.bodies) dropped.push_back(w.bodies()[b].x.head<2>());
  w.run_until(w.time_s() + kDrop_s);
  std::vector<double> travel;
  for (size_t k = 0; k < run.bodies.size(); ++k)
    travel.push_back((w.bodies()[run.bodies[k]].x.head<2>() - dropped[k]).norm());
  // Then laid down by hand for the tilt: for a second every clump is stopped every 0.02 s, so
  // that it tips onto a face it can rest on without gathering the speed to roll on; then it is
  // let go. (Left to settle alone, the clumps still rolling when the tilt started counted as
  // starting at its first degrees.)
  for (int k = 0; k < 50; ++k) {
    w.run_until(w.time_s() + 0.02);
    for (int b : run.bodies) w.stop_body(b);
  }
  settle(run, 1.0, 0.002);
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
  std::vector<double> t_on(run.bodies.size(), -1), runout_s;
  size_t started = 0, done = 0;
  const double g = std::abs(w.gravity().z()), t0 = w.time_s();
  double theta_deg = kStart_deg;
  const double t_end = t0 + (kEnd_deg - kStart_deg) / kRate_deg_s;
  while ((w.time_s() < t_end && done < run.bodies.size()) ||
         (started > done && w.time_s() < t_end + kRunoutWait_s)) {
    theta_deg = std::min(kEnd_deg, kStart_deg + kRate_deg_s * (w.time_s() - t0));
    const double th = theta_deg * M_PI / 180;
    w.set_gravity(g * Eigen::Vector3d(std::sin(th), 0, -std::cos(th)));
    w.advance(20);
    for (size_t k = 0; k < run.bodies.size(); ++k) {
      const int b = run.bodies[k];
      if (!w.body_active(b)) continue;
      const Body& B = w.bodies()[b];
      const double moved = (B.x - x0[k]).norm();
      if (t_on[k] < 0) {
        if (moved < reach[k]) continue;
        onset[k] = theta_deg;
        rolled[k] = B.q.angularDistance(q0[k]) > 20 * M_PI / 180;
        t_on[k] = w.time_s();
        ++started;
      }
      if (moved < kRunout_sizes * 3 * reach[k]) continue;  // (a reach is a third of its size)
      runout_s.push_back(w.time_s() - t_on[k]);
      w.remove_body(b);  // done: keeps it from running into the others
      ++done;
    }
  }
  for (size_t k = 0; k < run.bodies.size(); ++k)  // censored: still on their way
    if (t_on[k] >= 0 && w.body_active(run.bodies[k])) runout_s.push_back(w.time_s() - t_on[k]);
  double rolled_fraction = 0;
  for (char r : rolled) rolled_fraction += r;
  rolled_fraction /= std::max<size_t>(1, rolled.size());
  ExperimentResult r;
  r.scalars = {{"angle_deg", mean(onset)},
               {"angle_spread_deg", stdev(onset)},
               {"rolled_fraction", rolled_fraction},
               {"drop_travel_m", mean(travel)},
               // No clump started: the wait is all that is known (a lower bound).
               {"runout_time_s", runout_s.empty() ? kRunoutWait_s : mean(runout_s)},
               {"runout_spread_s", runout_s.empty() ? 0.0 : stdev(runout_s)},
               {"clumps", static_cast<double>(run.bodies.size())}};
  r.clumps = static_cast<int>(run.bodies.size());
  r.simulated_s = w.time_s();
  r.sphere_steps = w.steps() * static_cast<int64_t>(w.sphere_count());
  return r;
}

}  // namespace dem::lab
