#include "shapefit/surface_objective.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "exp_nonpositive.h"

namespace shapefit {
namespace {

// Whether the lists made for `listed` still hold for `now` (same spheres, none moved > skin).
bool lists_hold(const NearSpheres& n, const std::vector<clumplib::Sphere>& now, double cutoff) {
  if (n.cutoff_m != cutoff || n.listed_at.size() != now.size()) return false;
  for (size_t i = 0; i < now.size(); ++i)
    if ((now[i].centre_m - n.listed_at[i].centre_m).norm() +
            std::abs(now[i].radius_m - n.listed_at[i].radius_m) >
        n.skin_m)
      return false;
  return true;
}

typedef double v4 __attribute__((vector_size(32)));  // four doubles, one AVX register

// The least of d[0 .. n), n >= 1, as four running minima (a minimum is exact in any order) in
// one vector: the compiler does not vectorise a min reduction by itself without -ffast-math.
inline double min_of(const double* d, int n) {
  v4 m = {d[0], d[0], d[0], d[0]};
  int j = 0;
  for (; j + 4 <= n; j += 4) {
    v4 x;
    std::memcpy(&x, d + j, sizeof x);
    m = x < m ? x : m;
  }
  double r = m[0];
  for (int l = 1; l < 4; ++l) r = m[l] < r ? m[l] : r;
  for (; j < n; ++j) r = d[j] < r ? d[j] : r;
  return r;
}

}  // namespace

// Compiled twice, for the x86-64 baseline and for AVX2 (picked when the program loads): the
// loops over spheres run 4 wide instead of 2. This source is compiled with -ffp-contract=off, so
// the two do the same roundings and give the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(ROCKCLUMP_NO_CLONES)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
double
surface_objective(const meshio::Vertices& V, const std::vector<clumplib::Sphere>& spheres, double k,
                  std::vector<double>* gradient, NearSpheres* lists) {
  const int n = static_cast<int>(V.rows());
  const int m = static_cast<int>(spheres.size());
  if (gradient) gradient->assign(4 * static_cast<size_t>(m), 0.0);
  if (n == 0 || m == 0) return 0.0;
  // Structure of arrays, so the distance pass over the spheres vectorises.
  std::vector<double> soa(7 * static_cast<size_t>(m));
  // (restrict: the arrays do not overlap, so the loops need no run-time overlap checks)
  double* __restrict cx = soa.data();
  double* __restrict cy = cx + m;
  double* __restrict cz = cy + m;
  double* __restrict rr = cz + m;
  double* __restrict d = rr + m;
  double* __restrict len = d + m;
  double* __restrict w = len + m;
  for (int i = 0; i < m; ++i) {
    cx[i] = spheres[i].centre_m.x();
    cy[i] = spheres[i].centre_m.y();
    cz[i] = spheres[i].centre_m.z();
    rr[i] = spheres[i].radius_m;
  }
  // exp(-k (d_i - d_min)) below e^-30 is dropped: it cannot change a double sum.
  const double cutoff = k > 0 ? 30.0 / k : 0.0;
  if (lists && !lists_hold(*lists, spheres, cutoff)) {
    // Renew: every sphere within cutoff + 2 skin of each vertex's nearest. The skin is the
    // cutoff (at least 1 % of the vertices' extent), so the lists are a few times the near set.
    const double extent = (V.colwise().maxCoeff() - V.colwise().minCoeff()).maxCoeff();
    lists->cutoff_m = cutoff;
    lists->skin_m = std::max(cutoff, 0.01 * extent);
    lists->listed_at = spheres;
    lists->first.assign(1, 0);
    lists->index.clear();
    ++lists->rebuilds;
    const double keep = cutoff + 2 * lists->skin_m;
    for (int p = 0; p < n; ++p) {
      const double x = V(p, 0), y = V(p, 1), z = V(p, 2);
      double dmin = INFINITY;
      for (int i = 0; i < m; ++i) {
        const double dx = x - cx[i], dy = y - cy[i], dz = z - cz[i];
        d[i] = std::sqrt(dx * dx + dy * dy + dz * dz) - rr[i];
        dmin = std::min(dmin, d[i]);
      }
      for (int i = 0; i < m; ++i)
        if (d[i] - dmin <= keep) lists->index.push_back(i);
      lists->first.push_back(static_cast<int>(lists->index.size()));
    }
  }
  std::vector<int> all;
  if (!lists) {
    all.resize(m);
    for (int i = 0; i < m; ++i) all[i] = i;
  }
  double* __restrict const G = gradient ? gradient->data() : nullptr;
  double total = 0;
  for (int p = 0; p < n; ++p) {
    const double x = V(p, 0), y = V(p, 1), z = V(p, 2);
    const int* cand = lists ? lists->index.data() + lists->first[p] : all.data();
    const int nc = lists ? lists->first[p + 1] - lists->first[p] : m;
    if (nc == m) {
      // Every sphere a candidate (lists are sphere-ordered, so j = i): a contiguous loop.
      for (int i = 0; i < m; ++i) {
        const double dx = x - cx[i], dy = y - cy[i], dz = z - cz[i];
        len[i] = std::sqrt(dx * dx + dy * dy + dz * dz);
        d[i] = len[i] - rr[i];
      }
    } else {
      for (int j = 0; j < nc; ++j) {
        const int i = cand[j];
        const double dx = x - cx[i], dy = y - cy[i], dz = z - cz[i];
        len[j] = std::sqrt(dx * dx + dy * dy + dz * dz);
        d[j] = len[j] - rr[i];
      }
    }
    const double dmin = min_of(d, nc);
    double s = dmin, zsum = 1;
    if (k > 0) {
      // The weights of every candidate in one branch-free loop, those beyond the cutoff zero;
      // summed in candidate order afterwards (adding a zero changes no sum).
      for (int j = 0; j < nc; ++j) {
        const double t = d[j] - dmin;
        const double keep = t <= cutoff ? 1.0 : 0.0;  // (a select, not a branch: e is finite)
        w[j] = keep * exp_nonpositive(-k * (t < cutoff ? t : cutoff));
      }
      zsum = 0;
      for (int j = 0; j < nc; ++j) zsum += w[j];
      s = dmin - std::log(zsum) / k;
    } else {
      std::fill(w, w + nc, 0.0);
      w[std::find(d, d + nc, dmin) - d] = 1.0;  // the first nearest
    }
    total += s * s;
    if (!G) continue;
    // d s / d d_i = w_i / zsum (softmax weights; one-hot for the exact min);
    // d d_i / d c_i = -(x - c_i) / |x - c_i|, d d_i / d r_i = -1. A zero weight adds nothing;
    // at a centre (len = 0) the direction is undefined and the term is left out. Each term is
    // 2 s times the normalised weight, rounded in that order: (2 s / zsum) w would save a
    // division but round otherwise, and the fits would no longer repeat earlier versions' bits.
    const double two_s = 2.0 * s;
    if (nc == m) {
      // j = i: one contiguous loop, arithmetic instead of the branches (a zero weight adds
      // zero; where len = 0 the divisor is made 1 and the quotient masked: len >= 0, so
      // len + 0 is len).
      for (int i = 0; i < m; ++i) {
        const double g = two_s * (w[i] / zsum);
        const double keep = len[i] > 0 ? 1.0 : 0.0;
        const double gl = keep * (g / (len[i] + (1.0 - keep)));
        G[4 * i] -= gl * (x - cx[i]);
        G[4 * i + 1] -= gl * (y - cy[i]);
        G[4 * i + 2] -= gl * (z - cz[i]);
        G[4 * i + 3] -= g;
      }
      continue;
    }
    for (int j = 0; j < nc; ++j) {
      if (w[j] == 0) continue;
      const int i = cand[j];
      const double g = two_s * (w[j] / zsum);
      double* gi = G + 4 * i;
      if (len[j] > 0) {
        const double gl = g / len[j];
        gi[0] -= gl * (x - cx[i]);
        gi[1] -= gl * (y - cy[i]);
        gi[2] -= gl * (z - cz[i]);
      }
      gi[3] -= g;
    }
  }
  if (G)
    for (int c = 0; c < 4 * m; ++c) G[c] /= n;
  return total / n;
}

}  // namespace shapefit
