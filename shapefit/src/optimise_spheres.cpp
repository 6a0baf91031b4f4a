#include "shapefit/optimise_spheres.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>

#include "meshio/mass_properties.h"
#include "shapefit/surface_objective.h"

namespace shapefit {
namespace {

// Where each centre's signed distance was last computed. A centre that was inside at depth d and
// has since moved less than d - margin is still deeper than the margin, so its penalty is zero
// without a query: the same result as querying, at a fraction of the cost.
struct LastDistance {
  Eigen::Vector3d at;
  double depth = -1;  // < 0: not inside, or not computed
};

struct Problem {
  const meshio::Mesh* mesh;
  const MeshDistance* sdf;
  double k, penalty, margin;
  int evaluations = 0;
  NearSpheres near;
  std::vector<LastDistance> last;
  double best = INFINITY;
  std::vector<double> best_x;
};

std::vector<clumplib::Sphere> unpack(const std::vector<double>& x) {
  std::vector<clumplib::Sphere> s(x.size() / 4);
  for (size_t i = 0; i < s.size(); ++i)
    s[i] = {Eigen::Vector3d(x[4 * i], x[4 * i + 1], x[4 * i + 2]), x[4 * i + 3]};
  return s;
}

std::vector<double> pack(const std::vector<clumplib::Sphere>& s) {
  std::vector<double> x;
  for (const auto& sp : s)
    x.insert(x.end(), {sp.centre_m.x(), sp.centre_m.y(), sp.centre_m.z(), sp.radius_m});
  return x;
}

// Objective plus a quadratic penalty on centres outside the mesh (signed distance above -margin).
double objective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  Problem& p = *static_cast<Problem*>(data);
  ++p.evaluations;
  const auto spheres = unpack(x);
  std::vector<double> g;
  double f = surface_objective(p.mesh->V, spheres, p.k, grad.empty() ? nullptr : &g, &p.near);
  p.last.resize(spheres.size());
  for (size_t i = 0; i < spheres.size(); ++i) {
    const Eigen::Vector3d& c = spheres[i].centre_m;
    LastDistance& last = p.last[i];
    if (last.depth > p.margin && (c - last.at).norm() < last.depth - p.margin) continue;
    Eigen::Vector3d ds;
    const double sd = p.sdf->signed_distance(c, &ds);
    last = {c, -sd};
    const double s = sd + p.margin;
    if (s <= 0) continue;
    f += p.penalty * s * s;
    if (!grad.empty())
      for (int d = 0; d < 3; ++d) g[4 * i + d] += 2 * p.penalty * s * ds[d];
  }
  if (!grad.empty()) grad = g;
  if (f < p.best) {
    p.best = f;
    p.best_x = x;
  }
  return f;
}

}  // namespace

OptimiseResult optimise_spheres(const meshio::Mesh& mesh, const MeshDistance& sdf,
                                const std::vector<clumplib::Sphere>& start,
                                const OptimiseOptions& o) {
  OptimiseResult res;
  res.spheres = start;
  res.objective_start_m2 = surface_objective(mesh.V, start, 0.0);
  res.objective_end_m2 = res.objective_start_m2;
  if (start.empty()) return res;
  const Eigen::Vector3d lo = mesh.V.colwise().minCoeff().transpose(),
                        hi = mesh.V.colwise().maxCoeff().transpose();
  const double L = (hi - lo).maxCoeff();
  const double h = sdf.voxel_m();
  const double d_eq = meshio::mass_properties(mesh).equivalent_diameter_m;

  std::vector<double> lb, ub;
  for (size_t i = 0; i < start.size(); ++i) {
    lb.insert(lb.end(), {lo.x(), lo.y(), lo.z(), o.min_radius_fraction * L});
    ub.insert(ub.end(), {hi.x(), hi.y(), hi.z(), L});
  }
  std::vector<double> x = pack(start);
  for (size_t j = 0; j < x.size(); ++j) x[j] = std::clamp(x[j], lb[j], ub[j]);
  for (double k_rel : o.sharpness_rounds) {
    Problem p{&mesh, &sdf, k_rel / d_eq, o.outside_penalty, h, 0, {}, {}, INFINITY, {}};
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(x.size()));
    opt.set_lower_bounds(lb);
    opt.set_upper_bounds(ub);
    opt.set_min_objective(objective, &p);
    opt.set_maxeval(o.max_evaluations_per_round);
    opt.set_ftol_rel(1e-10);
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {
      // roundoff_limited and similar: keep the best point seen (below).
    }
    if (!p.best_x.empty()) x = p.best_x;
    res.evaluations += p.evaluations;
  }
  // Centres still outside (the penalty is soft): step them inside along the distance gradient.
  std::vector<clumplib::Sphere> out = unpack(x);
  for (auto& s : out)
    for (int it = 0; it < 8; ++it) {
      Eigen::Vector3d g;
      const double d = sdf.signed_distance(s.centre_m, &g);
      if (d < 0) break;
      if (g.norm() < 1e-12) g = s.centre_m;  // on the medial axis: step towards the centroid
      s.centre_m -= (d + h) * g.normalized();
    }
  const double end = surface_objective(mesh.V, out, 0.0);
  if (end <= res.objective_start_m2) {
    res.spheres = out;
    res.objective_end_m2 = end;
  }
  return res;
}

}  // namespace shapefit
