// Angle of repose (Coetzee & Nel 2014, sec. 3.3): the 300 mm box, filled level, stands on a
// platform of its own size raised off the floor; its four sides are removed one at a time, the
// material slides off the open sides and the pile left on the platform has the angle of repose.
// The angle is fitted to the free surface along eight directions from the pile's centre (the
// four sides and the four diagonals): in a strip along each direction the surface height is the
// highest sphere top per bin, and a line fitted to the bins from 20 % to 90 % of the way to the
// platform's edge gives the slope.
#include <cmath>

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
  const Eigen::Vector2d c(L / 2, L / 2);
  Curve prof{"surface_profiles", {"direction_deg", "distance_m", "height_m"}, {}};
  std::vector<double> angles;
  for (int d = 0; d < 8; ++d) {
    const double phi = d * M_PI / 4;
    const Eigen::Vector2d u(std::cos(phi), std::sin(phi)), n(-u.y(), u.x());
    const double reach = (d % 2 ? std::sqrt(2.0) : 1.0) * L / 2;
    const int bins = 20;
    std::vector<double> top(bins, -INFINITY);
    for (size_t k = 0; k < w.sphere_count(); ++k) {
      if (!w.body_active(w.sphere_body(k))) continue;
      const Eigen::Vector3d p = w.sphere_position(k);
      if (p.z() < 0) continue;  // fallen off the platform
      const Eigen::Vector2d q = p.head<2>() - c;
      const double along = q.dot(u), across = q.dot(n);
      if (along < 0 || along >= reach || std::abs(across) > L / 8) continue;
      const int b = static_cast<int>(along / reach * bins);
      top[b] = std::max(top[b], p.z() + w.sphere_radius(k));
    }
    std::vector<double> x, y;
    for (int b = 0; b < bins; ++b) {
      const double along = (b + 0.5) / bins * reach;
      if (!std::isfinite(top[b])) continue;
      prof.rows.push_back({phi * 180 / M_PI, along, top[b]});
      if (along >= 0.2 * reach && along <= 0.9 * reach) x.push_back(along), y.push_back(top[b]);
    }
    if (x.size() < 3) continue;
    angles.push_back(std::atan(std::max(0.0, -line_fit(x, y).first)) * 180 / M_PI);
  }
  int left = 0;
  for (int b : run.bodies) left += w.body_active(b) && w.bodies()[b].x.z() > 0;
  r.scalars.insert(r.scalars.end(), {{"angle_deg", mean(angles)},
                                     {"angle_spread_deg", stdev(angles)},
                                     {"directions", static_cast<double>(angles.size())},
                                     {"clumps_on_platform", static_cast<double>(left)}});
  r.curves.push_back(prof);
  r.clumps = static_cast<int>(run.bodies.size());
  snapshot(run, o, "repose_seed" + std::to_string(seed));
  r.simulated_s = w.time_s();
  r.sphere_steps = w.steps() * static_cast<int64_t>(w.sphere_count());
  return r;
}

}  // namespace dem::lab
