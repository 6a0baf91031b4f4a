#include "shapefit/surface_objective.h"

#include <cmath>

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

}  // namespace

double surface_objective(const meshio::Vertices& V, const std::vector<clumplib::Sphere>& spheres,
                         double k, std::vector<double>* gradient, NearSpheres* lists) {
  const int n = static_cast<int>(V.rows());
  const int m = static_cast<int>(spheres.size());
  if (gradient) gradient->assign(4 * static_cast<size_t>(m), 0.0);
  if (n == 0 || m == 0) return 0.0;
  // Structure of arrays, so the distance pass over the spheres vectorises.
  std::vector<double> cx(m), cy(m), cz(m), rr(m), d(m), len(m), w;
  std::vector<int> near;
  near.reserve(m);
  w.reserve(m);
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
  double total = 0;
  for (int p = 0; p < n; ++p) {
    const double x = V(p, 0), y = V(p, 1), z = V(p, 2);
    const int* cand = lists ? lists->index.data() + lists->first[p] : all.data();
    const int nc = lists ? lists->first[p + 1] - lists->first[p] : m;
    if (nc == m) {
      // Every sphere a candidate (lists are sphere-ordered, so j = i): a contiguous loop that
      // vectorises.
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
    int jmin = 0;
    for (int j = 1; j < nc; ++j)
      if (d[j] < d[jmin]) jmin = j;
    const double dmin = d[jmin];
    double s = dmin;
    near.clear();
    w.clear();
    if (k > 0) {
      double zsum = 0;
      for (int j = 0; j < nc; ++j)
        if (d[j] - dmin <= cutoff) {
          near.push_back(j);
          w.push_back(std::exp(-k * (d[j] - dmin)));
          zsum += w.back();
        }
      s = dmin - std::log(zsum) / k;
      for (double& wi : w) wi /= zsum;
    } else {
      near.push_back(jmin);
      w.push_back(1.0);
    }
    total += s * s;
    if (!gradient) continue;
    // d s / d d_i = w_i (softmax weights; one-hot for the exact min);
    // d d_i / d c_i = -(x - c_i) / |x - c_i|, d d_i / d r_i = -1.
    for (size_t q = 0; q < near.size(); ++q) {
      const int j = near[q], i = cand[j];
      const double g = 2.0 * s * w[q];
      double* gi = gradient->data() + 4 * i;
      if (len[j] > 0) {
        const double gl = g / len[j];
        gi[0] -= gl * (x - cx[i]);
        gi[1] -= gl * (y - cy[i]);
        gi[2] -= gl * (z - cz[i]);
      }
      gi[3] -= g;
    }
  }
  if (gradient)
    for (double& g : *gradient) g /= n;
  return total / n;
}

}  // namespace shapefit
