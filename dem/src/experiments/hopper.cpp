// Hopper discharge (Coetzee & Nel 2014, sec. 4.1): about 122 kg of rock in a hopper whose
// rectangular outlet is closed by two horizontal trapdoors; the doors are pulled apart to
// openings of 0.15, 0.25 and 0.40 m and the mass in the hopper is recorded against time.
// The study shows the hopper's other dimensions only in a figure; these are ours (docs/
// experiments.md): a square hopper 0.60 m across at the top, converging over 0.20 m to a
// 0.40 x 0.40 m outlet, with a vertical section above; the doors open to a slot of the given
// width across the full 0.40 m length (instantly: the pull takes a fraction of a second in the
// lab). One fill is shared by the three openings. A Beverloo-type law for a slot,
// W = C rho_b sqrt(g) L (b - k d)^1.5, is fitted across the openings.
#include <cmath>

#include "dem/dem_error.h"
#include "lab.h"

namespace dem::lab {

namespace {
constexpr double kTop_m = 0.60, kOutlet_m = 0.40, kConverging_m = 0.20, kMass_kg = 122;
constexpr double kOpenings_m[3] = {0.15, 0.25, 0.40};

void quad(World& w, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
          const Eigen::Vector3d& d, double friction, const std::string& name, double start_s = 0,
          double end_s = INFINITY) {
  Wall q;
  q.kind = Wall::Kind::triangles;
  q.name = name;
  q.friction = friction;
  q.triangles = {{a, b, c}, {a, c, d}};
  q.start_s = start_s;
  q.end_s = end_s;
  w.add_wall(q);
}
}  // namespace

ExperimentResult hopper(const clumplib::Library& lib, const Properties& props,
                        const ExperimentOptions& o, uint64_t seed) {
  // Full size: the number of clumps that weigh 122 kg.
  double mass_mean = 0;
  int n = 0;
  for (const auto& t : lib.templates)
    if (const auto* c = t.with_spheres(props.spheres_per_clump))
      mass_mean += c->clump.mass(props.mass_model).mass_kg, ++n;
  mean_clump_volume_m3(lib, props);
  mass_mean *= props.particle_density_kg_m3 / lib.particle_density_kg_m3 / n;
  const int full = static_cast<int>(std::ceil(kMass_kg / mass_mean));
  const double s = scale_for(o.particles, full);
  const int count = o.particles > 0 ? o.particles : full;
  const double T = kTop_m * s / 2, B = kOutlet_m * s / 2, Hc = kConverging_m * s;
  Run run(props);
  World& w = run.world;
  const double mu = props.wall_friction;
  const double Htop = Hc + 2.5 * kTop_m * s;  // vertical section, tall enough to pour into
  // Converging section (outlet at z = 0) and the vertical section above it.
  quad(w, {-B, -B, 0}, {B, -B, 0}, {T, -T, Hc}, {-T, -T, Hc}, mu, "cone y0");
  quad(w, {B, -B, 0}, {B, B, 0}, {T, T, Hc}, {T, -T, Hc}, mu, "cone x1");
  quad(w, {B, B, 0}, {-B, B, 0}, {-T, T, Hc}, {T, T, Hc}, mu, "cone y1");
  quad(w, {-B, B, 0}, {-B, -B, 0}, {-T, -T, Hc}, {-T, T, Hc}, mu, "cone x0");
  quad(w, {-T, -T, Hc}, {T, -T, Hc}, {T, -T, Htop}, {-T, -T, Htop}, mu, "side y0");
  quad(w, {T, -T, Hc}, {T, T, Hc}, {T, T, Htop}, {T, -T, Htop}, mu, "side x1");
  quad(w, {T, T, Hc}, {-T, T, Hc}, {-T, T, Htop}, {T, T, Htop}, mu, "side y1");
  quad(w, {-T, T, Hc}, {-T, -T, Hc}, {-T, -T, Htop}, {-T, T, Htop}, mu, "side x0");
  const int doors = static_cast<int>(w.walls().size());
  quad(w, {-B - 0.05 * s, -B - 0.05 * s, 0}, {B + 0.05 * s, -B - 0.05 * s, 0},
       {B + 0.05 * s, B + 0.05 * s, 0}, {-B - 0.05 * s, B + 0.05 * s, 0}, mu, "doors closed");
  pour(run, lib, props, count, Eigen::Vector3d(-T, -T, Hc + 0.4 * kTop_m * s),
       Eigen::Vector3d(T, T, Htop - 0.05 * s), seed);
  if (o.progress) o.progress("poured " + std::to_string(run.bodies.size()) + " clumps");
  settle(run, 2.0 + 2.0 * std::sqrt(s), 0.02);
  const World::State filled = w.save_state();
  const double t_fill = w.time_s();
  auto mass_in = [&] {
    double m = 0;
    for (int b : run.bodies)
      if (w.body_active(b) && w.bodies()[b].x.z() > 0) m += w.bodies()[b].mass_kg;
    return m;
  };
  const double m0 = mass_in();
  // Bulk density of the fill: its mass over the hopper volume below its surface height.
  double top = 0, d_mean = 0, vol = 0;
  for (size_t k = 0; k < w.sphere_count(); ++k)
    top = std::max(top, w.sphere_position(k).z() + w.sphere_radius(k));
  for (size_t i = 0; i < run.bodies.size(); ++i)
    d_mean += std::cbrt(6 * run.union_volume_m3[i] / M_PI);
  d_mean /= run.bodies.size();
  const double h_fill = std::max(0.0, top - Hc);
  vol = Hc / 3 * (4 * B * B + 4 * T * T + 4 * B * T) + 4 * T * T * h_fill;
  const double rho_b = m0 / vol;

  ExperimentResult r;
  Curve curve{"mass_time", {"opening_m", "time_s", "mass_kg"}, {}};
  std::vector<double> widths, rates;
  double simulated = t_fill;
  const double L = kOutlet_m * s;
  for (double opening_full : kOpenings_m) {
    const double b = opening_full * s;
    w.load_state(filled);
    // The doors open: the closed doors go, two doors outside the slot [-b/2, b/2] come.
    const double t0 = w.time_s();
    w.walls()[doors].end_s = t0;
    const size_t added = w.walls().size();
    quad(w, {-B - 0.05 * s, -B - 0.05 * s, 0}, {-b / 2, -B - 0.05 * s, 0},
         {-b / 2, B + 0.05 * s, 0}, {-B - 0.05 * s, B + 0.05 * s, 0}, mu, "door x0", t0);
    quad(w, {b / 2, -B - 0.05 * s, 0}, {B + 0.05 * s, -B - 0.05 * s, 0},
         {B + 0.05 * s, B + 0.05 * s, 0}, {b / 2, B + 0.05 * s, 0}, mu, "door x1", t0);
    std::vector<double> t, m;
    double last_change = t0;
    double m_prev = m0;
    while (w.time_s() - t0 < 8.0 * std::sqrt(s) + 2) {
      w.run_until(w.time_s() + 0.02);
      for (int bi : run.bodies)
        if (w.body_active(bi) && w.bodies()[bi].x.z() < -0.3 * s) w.remove_body(bi);
      const double mi = mass_in();
      t.push_back(w.time_s() - t0), m.push_back(mi);
      curve.rows.push_back({opening_full, w.time_s() - t0, mi});
      if (m_prev - mi > 1e-3 * m0) last_change = w.time_s();
      m_prev = mi;
      if (w.time_s() - last_change > 0.5) break;  // the flow has stopped
    }
    // The steady part: between 20 % and 80 % of what flowed out.
    const double out = m0 - m.back();
    std::vector<double> ts, ms;
    for (size_t i = 0; i < t.size(); ++i)
      if (m0 - m[i] >= 0.2 * out && m0 - m[i] <= 0.8 * out) ts.push_back(t[i]), ms.push_back(m[i]);
    simulated += w.time_s() - t0;
    // Nothing flowed (an arch over the opening, or a sample too small for it): the rate is 0,
    // not the slope of a constant (1e-31 kg/s, which then entered the Beverloo fit).
    const bool flowed = out > 1e-3 * m0;
    double rate = 0;
    if (flowed && ts.size() >= 3) rate = -line_fit(ts, ms).first;
    if (flowed && !(rate > 0)) {
      // A flow too short or too stepwise for the steady part's line (a sample of a few clumps,
      // falling one at a time: the 20-80 % part was one plateau, and its slope 0): its mean
      // rate, what flowed over the samples from the first drop to the last (one sample at least).
      size_t first = t.size(), last = 0;
      for (size_t i = 0; i < t.size(); ++i) {
        if (m0 - m[i] <= 1e-3 * m0) continue;
        first = std::min(first, i);
        if ((i ? m[i - 1] : m0) - m[i] > 1e-3 * m0) last = i;
      }
      const double t_from = first > 0 ? t[first - 1] : 0.0;
      rate = out / std::max(t[last] - t_from, 0.02);
    }
    char key[64];
    std::snprintf(key, sizeof key, "discharge_rate_%.2f_m_kg_s", opening_full);
    r.scalars.push_back({key, rate});
    std::snprintf(key, sizeof key, "residual_mass_%.2f_m_kg", opening_full);
    r.scalars.push_back({key, m.back()});
    if (rate > 0) widths.push_back(b), rates.push_back(rate);
    snapshot(run, o,
             "hopper_" + std::to_string(static_cast<int>(opening_full * 100)) + "cm_seed" +
                 std::to_string(seed));
    w.walls().resize(added);  // the doors of this opening go with it
    if (o.progress) o.progress("opening " + std::to_string(opening_full) + " m done");
  }
  // Beverloo for a slot: (W / (rho_b sqrt(g) L))^(2/3) = C^(2/3) (b - k d), linear in b.
  double C = NAN, k = NAN;
  if (widths.size() >= 2) {
    std::vector<double> y;
    for (double q : rates) y.push_back(std::pow(q / (rho_b * std::sqrt(9.81) * L), 2.0 / 3.0));
    const auto [a, c0] = line_fit(widths, y);
    if (a > 0) C = std::pow(a, 1.5), k = -c0 / a / d_mean;
  }
  r.scalars.push_back({"fill_mass_kg", m0});
  r.scalars.push_back({"fill_bulk_density_kg_m3", rho_b});
  r.scalars.push_back({"beverloo_C", C});
  r.scalars.push_back({"beverloo_k", k});
  r.scalars.push_back({"scale", s});
  r.curves.push_back(curve);
  r.clumps = static_cast<int>(run.bodies.size());
  r.simulated_s = simulated;
  r.sphere_steps = w.steps() * static_cast<int64_t>(w.sphere_count());
  return r;
}

}  // namespace dem::lab
