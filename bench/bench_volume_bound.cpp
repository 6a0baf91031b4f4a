// How small can missing + excess volume be for any union of N spheres? On the CLUMP code's simple
// shapes (ellipsoid, octahedron, cube) this searches for the union with the least missing + excess
// volume directly, from the fit's clump and from random starts, and prints the best found beside
// the fit's and beside half the CLUMP code's published figures (the goal).
//
// The search minimises a smooth symmetric difference on a regular grid of sample points p_k with
// cell volume h^3:
//   E = h^3 / V_shape * sum_k (u_k - I_k)^2,  u_k = 1 - exp(-sum_i softplus((r_i - |p_k - c_i|) /
//   eps))
// where I_k is 1 inside the shape and u_k is a smooth "inside the union" (1 - prod_i (1 - s_i) with
// s_i the logistic of the signed depth in sphere i). eps shrinks over rounds; NLopt L-BFGS with the
// analytic gradient. Every candidate is then measured exactly (shapefit::clump_metrics, the same
// column integrals as the fit's report), so the grid only guides the search.
// The grid is L/40: fine enough at N = 10 (spheres of about L/4), too coarse to improve on the
// fit at N = 35 and above (there the search only returns the fit), so the default is N = 10.
// Usage: [STARTS=K] [HOPS=K] bench_volume_bound [N...]   (default 10; about 3 minutes on two
// cores)
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlopt.hpp>
#include <random>
#include <string>
#include <vector>

#include "bench_args.h"
#include "shapefit/clump_metrics.h"
#include "shapefit/fit_clump.h"
#include "simple_shapes.h"

namespace {

// Sample points in the shape's bounding box grown by 15 % each side, in units of the longest dim.
struct Samples {
  std::vector<Eigen::Vector3d> p;  // scaled: (x - origin) / L
  std::vector<char> in;
  Eigen::Vector3d origin_m;
  double L_m = 0, h = 0, cell_over_volume = 0;  // spacing; h^3 / V_shape (scaled)
};

Samples make_samples(const bench::SimpleShape& shape, int cells_per_L) {
  Samples s;
  const Eigen::Vector3d lo = shape.mesh.V.colwise().minCoeff().transpose();
  const Eigen::Vector3d hi = shape.mesh.V.colwise().maxCoeff().transpose();
  s.L_m = (hi - lo).maxCoeff();
  s.origin_m = lo - 0.15 * s.L_m * Eigen::Vector3d::Ones();
  const double h = s.h = 1.0 / cells_per_L;
  const Eigen::Vector3d extent = (hi - lo) / s.L_m + 0.3 * Eigen::Vector3d::Ones();
  const Eigen::Vector3i n = (extent / h).array().ceil().cast<int>();
  int inside = 0;
  for (int i = 0; i < n.x(); ++i)
    for (int j = 0; j < n.y(); ++j)
      for (int k = 0; k < n.z(); ++k) {
        const Eigen::Vector3d q = (Eigen::Vector3d(i, j, k) + 0.5 * Eigen::Vector3d::Ones()) * h;
        s.p.push_back(q);
        const bool in = shape.inside(s.origin_m + q * s.L_m);
        s.in.push_back(in);
        inside += in;
      }
  s.cell_over_volume = 1.0 / inside;  // the shape's volume is its inside cells
  return s;
}

double softplus(double z) { return z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z)); }

// E and its gradient in x = [c_x, c_y, c_z, r] per sphere (scaled units). Blocks of points run in
// parallel, and their gradients are summed in block order, so the result does not depend on the
// thread count.
double smooth_symmetric_difference(const Samples& s, double eps, const std::vector<double>& x,
                                   std::vector<double>& grad) {
  const int n = static_cast<int>(x.size() / 4);
  constexpr int kBlock = 2048;
  const int blocks = static_cast<int>((s.p.size() + kBlock - 1) / kBlock);
  std::vector<double> block_loss(blocks, 0.0);
  std::vector<std::vector<double>> block_grad(blocks, std::vector<double>(x.size(), 0.0));
  tbb::parallel_for(0, blocks, [&](int b) {
    std::vector<double> z(n), d(n);
    double loss = 0;
    auto& g = block_grad[b];
    const size_t end = std::min(s.p.size(), static_cast<size_t>(b + 1) * kBlock);
    for (size_t k = static_cast<size_t>(b) * kBlock; k < end; ++k) {
      double sum = 0;
      for (int i = 0; i < n; ++i) {
        d[i] = (s.p[k] - Eigen::Vector3d(x[4 * i], x[4 * i + 1], x[4 * i + 2])).norm();
        z[i] = (x[4 * i + 3] - d[i]) / eps;
        if (z[i] > -40) sum += softplus(z[i]);
      }
      const double q = std::exp(-sum), u = 1 - q, res = u - s.in[k];
      loss += res * res;
      if (std::abs(res) < 1e-12) continue;
      for (int i = 0; i < n; ++i) {
        if (z[i] < -40) continue;
        // dE/dz_i = 2 res q sigma(z_i); dz/dr = 1/eps, dz/dc = (p - c) / (|p - c| eps).
        const double gi = 2 * res * q / (1 + std::exp(-z[i])) / eps;
        g[4 * i + 3] += gi;
        if (d[i] > 1e-12)
          for (int a = 0; a < 3; ++a) g[4 * i + a] += gi * (s.p[k][a] - x[4 * i + a]) / d[i];
      }
    }
    block_loss[b] = loss;
  });
  double loss = 0;
  if (!grad.empty()) std::fill(grad.begin(), grad.end(), 0.0);
  for (int b = 0; b < blocks; ++b) {
    loss += block_loss[b];
    if (!grad.empty())
      for (size_t j = 0; j < x.size(); ++j) grad[j] += block_grad[b][j] * s.cell_over_volume;
  }
  return loss * s.cell_over_volume;
}

struct Context {
  const Samples* s;
  double eps;
};

double nlopt_objective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  const auto* c = static_cast<const Context*>(data);
  return smooth_symmetric_difference(*c->s, c->eps, x, grad);
}

std::vector<clumplib::Sphere> search(const Samples& s, std::vector<clumplib::Sphere> start) {
  std::vector<double> x;
  for (const auto& sp : start) {
    const Eigen::Vector3d c = (sp.centre_m - s.origin_m) / s.L_m;
    x.insert(x.end(), {c.x(), c.y(), c.z(), sp.radius_m / s.L_m});
  }
  std::vector<double> lo(x.size()), hi(x.size());
  for (size_t i = 0; i < x.size(); i += 4) {
    for (int a = 0; a < 3; ++a) lo[i + a] = 0, hi[i + a] = 1.6;
    lo[i + 3] = 0.01, hi[i + 3] = 1.0;  // radii as the fit bounds them below: 1 % of L
    for (int a = 0; a < 4; ++a) x[i + a] = std::clamp(x[i + a], lo[i + a], hi[i + a]);
  }
  for (double eps : {0.05, 0.02, 0.01}) {
    Context c{&s, eps};
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(x.size()));
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(nlopt_objective, &c);
    opt.set_maxeval(300);
    opt.set_ftol_rel(1e-7);
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const nlopt::roundoff_limited&) {
      // the best point so far is in x
    }
  }
  for (size_t i = 0; i < start.size(); ++i) {
    start[i].centre_m = s.origin_m + s.L_m * Eigen::Vector3d(x[4 * i], x[4 * i + 1], x[4 * i + 2]);
    start[i].radius_m = s.L_m * x[4 * i + 3];
  }
  return start;
}

// N spheres centred on random inside samples, each of 1.5 V / N (the union then overlaps).
std::vector<clumplib::Sphere> random_start(const Samples& s, int n, unsigned seed) {
  std::vector<size_t> inside;
  for (size_t k = 0; k < s.p.size(); ++k)
    if (s.in[k]) inside.push_back(k);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, inside.size() - 1);
  // The shape's volume is its inside cells: count x h^3 (scaled).
  const double v = inside.size() * s.h * s.h * s.h;
  const double r = std::cbrt(1.5 * v / n * 3 / (4 * M_PI));
  std::vector<clumplib::Sphere> out(n);
  for (auto& sp : out) {
    sp.centre_m = s.origin_m + s.L_m * s.p[inside[pick(rng)]];
    sp.radius_m = r * s.L_m;
  }
  return out;
}

double missing_plus_excess(const std::vector<clumplib::Sphere>& sp, const meshio::Mesh& mesh) {
  const auto m = shapefit::clump_metrics(sp, mesh);
  return m.missing_volume_pct + m.excess_volume_pct;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> Ns;
  for (int i = 1; i < argc; ++i)
    Ns.push_back(
        static_cast<int>(benchargs::integer(argv[i], 1, 1000, "bench_volume_bound [N...]")));
  if (Ns.empty()) Ns = {10};
  // STARTS=K random starts (default 12 at N <= 10, 4 at 35, 2 above) and HOPS=K searches from
  // the best so far shaken (default 0), for a longer search.
  auto env_count = [](const char* name, int fallback) {
    const char* v = std::getenv(name);
    return v ? static_cast<int>(benchargs::integer(v, 0, 10000, name)) : fallback;
  };
  const int starts = env_count("STARTS", -1), hops = env_count("HOPS", 0);
  // Half the CLUMP code's figures (|net|, its spheres inside): 12-22 % at N = 10, 7-15 % at 35,
  // 1-6 % at 75, over its shapes. Which figure is which shape is not given, so the goal for any
  // one shape lies between half the smallest and half the largest.
  auto goal_lo = [](int n) { return n <= 10 ? 6.0 : n <= 35 ? 3.5 : 0.5; };
  auto goal_hi = [](int n) { return n <= 10 ? 11.0 : n <= 35 ? 7.5 : 3.0; };
  std::printf("%-22s %4s %10s %17s %7s %12s\n", "shape", "N", "fit m+e %", "best found m+e %",
              "starts", "goal %");
  for (const auto& shape : bench::simple_shapes()) {
    const Samples s = make_samples(shape, 40);
    for (int n : Ns) {
      shapefit::FitOptions o;
      o.spheres = n;
      const auto fit = shapefit::spheres_in_scan_frame(shapefit::fit_clump(shape.mesh, o).clump);
      const double fit_me = missing_plus_excess(fit, shape.mesh);
      double best = fit_me;
      std::vector<clumplib::Sphere> best_spheres = fit;
      auto consider = [&](const std::vector<clumplib::Sphere>& start) {
        const auto found = search(s, start);
        const double me = missing_plus_excess(found, shape.mesh);
        if (me < best) best = me, best_spheres = found;
      };
      const int random_starts = starts >= 0 ? starts : n <= 10 ? 12 : n <= 35 ? 4 : 2;
      for (int k = 0; k <= random_starts; ++k)
        consider(k == 0 ? fit : random_start(s, n, 1000u * n + k));
      // Hops: the best so far, shaken (centres by 3 % of L, radii by 5 %), searched again.
      std::mt19937_64 rng(77u * n);
      std::normal_distribution<double> normal(0.0, 1.0);
      for (int k = 0; k < hops; ++k) {
        std::vector<clumplib::Sphere> shaken = best_spheres;
        for (auto& sp : shaken) {
          for (int a = 0; a < 3; ++a) sp.centre_m[a] += 0.03 * s.L_m * normal(rng);
          sp.radius_m *= std::max(0.5, 1 + 0.05 * normal(rng));
        }
        consider(shaken);
      }
      std::printf("%-22s %4d %10.2f %17.2f %7d %5.1f - %4.1f\n", shape.name.c_str(), n, fit_me,
                  best, random_starts + 1 + hops, goal_lo(n), goal_hi(n));
      std::fflush(stdout);
    }
  }
  return 0;
}
