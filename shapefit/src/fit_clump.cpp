#include "shapefit/fit_clump.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "meshio/mass_properties.h"
#include "shapefit/body_frame.h"
#include "shapefit/clump_mass_models.h"
#include "shapefit/clump_metrics.h"
#include "vdb.h"

namespace shapefit {

namespace {

// The fit's start and optimiser work at the scale of rocks, from a millimetre to a kilometre
// across: NLopt's L-BFGS stops on an absolute gradient norm, and the objective's gradient
// scales with the size, so a sand grain in micrometres (7 um across) stopped after a few steps,
// at three times the volume error of the same shape in centimetres. A mesh outside that range is
// fitted scaled by a power of two (exact in floating point), to 16 to 31 mm across, and its
// spheres scaled back; inside it the exponent is 0 and nothing changes.
int fit_scale_exponent(double L) {
  if (!(L > 0) || (L >= std::ldexp(1.0, -10) && L <= std::ldexp(1.0, 10))) return 0;
  return -static_cast<int>(std::floor(std::log2(L))) - 6;
}

meshio::Mesh scaled(const meshio::Mesh& m, int e) {
  meshio::Mesh out = m;
  out.V = out.V.unaryExpr([e](double v) { return std::ldexp(v, e); });
  return out;
}

}  // namespace

FitReport fit_clump(const meshio::Mesh& scan_mesh, const FitOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.spheres < 1 || o.spheres > kMaxSpheres)
    throw std::invalid_argument("the number of spheres must be between 1 and " +
                                std::to_string(kMaxSpheres) + ", not " + std::to_string(o.spheres));
  if (!(o.density_kg_m3 > 0) || !std::isfinite(o.density_kg_m3))
    throw std::invalid_argument("the particle density must be positive");
  const meshio::MassProperties mp = meshio::mass_properties(scan_mesh);
  const BodyFrame frame = body_frame(mp);
  const meshio::Mesh body = to_body_frame(scan_mesh, frame);

  FitReport r;
  auto lap = [t = std::chrono::steady_clock::now()]() mutable {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - t).count();
    t = now;
    return s;
  };
  const double size_m = (body.V.colwise().maxCoeff() - body.V.colwise().minCoeff()).maxCoeff();
  const int e = fit_scale_exponent(size_m);
  // (Scaled by 2^e the size is exactly ldexp(size, e); at e = 0 the body itself, not a copy.)
  const meshio::Mesh rescaled = e != 0 ? scaled(body, e) : meshio::Mesh{};
  const meshio::Mesh& fit_mesh = e != 0 ? rescaled : body;
  const double L = std::ldexp(size_m, e);
  const MeshDistance distance(fit_mesh, L * o.distance_voxel_fraction);
  const auto start = init_spheres(distance, o.spheres, o.init);
  std::vector<clumplib::Sphere> spheres = start;
  r.seconds_start = lap();
  if (o.optimise_spheres) {
    const OptimiseResult opt = optimise_spheres(fit_mesh, distance, start, o.optimise);
    spheres = opt.spheres;
    r.objective_start_m2 = std::ldexp(opt.objective_start_m2, -2 * e);
    r.objective_end_m2 = std::ldexp(opt.objective_end_m2, -2 * e);
    r.evaluations = opt.evaluations;
  }
  if (e != 0)
    for (clumplib::Sphere& sp : spheres) {
      sp.centre_m = sp.centre_m.unaryExpr([e](double v) { return std::ldexp(v, -e); });
      sp.radius_m = std::ldexp(sp.radius_m, -e);
    }
  r.seconds_optimise = lap();
  r.clump.spheres = spheres;
  r.clump.rotation = frame.rotation;
  r.clump.translation_m = frame.translation_m;
  ColumnIntegrals columns;
  r.clump.metrics = detail::clump_metrics_with_columns(spheres, body, o.volume_rel_tol, &columns);
  r.seconds_metrics = lap();
  r.clump.mass_models =
      detail::clump_mass_models_with_columns(spheres, body, o.density_kg_m3, columns);
  r.seconds_mass = lap();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

ToleranceReport fit_clump_to_tolerance(const meshio::Mesh& scan_mesh, double tolerance_pct,
                                       FitOptions o) {
  if (!(tolerance_pct > 0))
    throw std::invalid_argument("the tolerance must be a positive percentage");
  ToleranceReport best;
  double best_err = INFINITY;
  const auto t0 = std::chrono::steady_clock::now();
  for (int n = std::max(1, o.spheres);;) {
    o.spheres = n;
    FitReport r = fit_clump(scan_mesh, o);
    const double err = r.clump.metrics.missing_volume_pct + r.clump.metrics.excess_volume_pct;
    if (err < best_err) {
      best_err = err;
      best.fit = r;
    }
    if (err < tolerance_pct) {
      best.fit = r;
      best.met = true;
      break;
    }
    if (n >= kMaxSpheres) break;
    n = std::min(kMaxSpheres, std::max(n + 1, static_cast<int>(std::ceil(n * 1.25))));
  }
  best.fit.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

std::vector<clumplib::Sphere> spheres_in_scan_frame(const clumplib::Clump& c) {
  std::vector<clumplib::Sphere> out;
  for (const auto& s : c.spheres)
    out.push_back({c.rotation * s.centre_m + c.translation_m, s.radius_m});
  return out;
}

}  // namespace shapefit
