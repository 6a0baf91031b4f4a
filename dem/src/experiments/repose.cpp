// Angle of repose (Coetzee & Nel 2014, sec. 3.3): the 300 mm box, filled level, stands on a
// platform of its own size raised off the floor; its four sides are removed one at a time, the
// material slides off the open sides and the pile left on the platform has the angle of repose.
// The study read it on the pile's flanks (an inclinometer, and image processing of the profile):
// here each of the four flanks, split in two halves, gets the steepest slope of a plane fitted
// to the pile's upper envelope (dem/pile_angle.h).
#include <cmath>

#include "dem/pile_angle.h"
#include "lab.h"

namespace dem::lab {

ExperimentResult repose(const clumplib::Library& lib, const Properties& props,
                        const ExperimentOptions& o, uint64_t seed) {
  Run run(props);
  const double L = fill_box(run, lib, props, o, seed);
  // The study's repose test starts from the bulk density test's full box: its results come with
  // this one's, as "fill.<result>" (so a lab that needs both fills the box once).
  ExperimentResult r;
  measure_fill(run, L, "fill.", r);
  const double s = L / 0.3;
  // Walls 1..4 are the sides (x0, x1, y0, y1); the floor (0) is the platform.
  for (int side = 1; side <= 4; ++side) {
    run.world.walls()[side].end_s = run.world.time_s();
    if (o.progress) o.progress("side " + std::to_string(side) + " removed");
    settle(run, 1.0 + 1.5 * std::sqrt(s), 0.01, -0.5 * L);
  }
  const World& w = run.world;
  const PileAngles pile = pile_angle(w, L);
  Curve prof{"surface_profiles", {"half_flank", "distance_m", "height_m"}, {}};
  for (size_t f = 0; f < pile.profiles.size(); ++f)
    for (const Eigen::Vector2d& q : pile.profiles[f])
      prof.rows.push_back({static_cast<double>(f), q.x(), q.y()});
  const std::vector<double>& angles = pile.angles_deg;
  int left = 0;
  for (int b : run.bodies) left += w.body_active(b) && w.bodies()[b].x.z() > 0;
  r.scalars.insert(r.scalars.end(), {{"angle_deg", mean(angles)},
                                     {"angle_spread_deg", stdev(angles)},
                                     {"half_flanks", static_cast<double>(angles.size())},
                                     {"clumps_on_platform", static_cast<double>(left)}});
  r.curves.push_back(prof);
  r.clumps = static_cast<int>(run.bodies.size());
  snapshot(run, o, "repose_seed" + std::to_string(seed));
  r.simulated_s = w.time_s();
  r.sphere_steps = w.steps() * static_cast<int64_t>(w.sphere_count());
  return r;
}

}  // namespace dem::lab
