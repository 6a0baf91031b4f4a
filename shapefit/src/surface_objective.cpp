#include "shapefit/surface_objective.h"

#include <cmath>

namespace shapefit {

double surface_objective(const meshio::Vertices& V, const std::vector<clumplib::Sphere>& spheres,
                         double k, std::vector<double>* gradient) {
  const int n = static_cast<int>(V.rows());
  const int m = static_cast<int>(spheres.size());
  if (gradient) gradient->assign(4 * static_cast<size_t>(m), 0.0);
  if (n == 0 || m == 0) return 0.0;
  // Structure of arrays, so the distance pass over the spheres vectorises.
  std::vector<double> cx(m), cy(m), cz(m), rr(m), d(m);
  for (int i = 0; i < m; ++i) {
    cx[i] = spheres[i].centre_m.x();
    cy[i] = spheres[i].centre_m.y();
    cz[i] = spheres[i].centre_m.z();
    rr[i] = spheres[i].radius_m;
  }
  std::vector<int> near;
  std::vector<double> w;
  near.reserve(m);
  w.reserve(m);
  // exp(-k (d_i - d_min)) below e^-30 is dropped: it cannot change a double sum.
  const double cutoff = k > 0 ? 30.0 / k : 0.0;
  double total = 0;
  for (int p = 0; p < n; ++p) {
    const double x = V(p, 0), y = V(p, 1), z = V(p, 2);
    for (int i = 0; i < m; ++i) {
      const double dx = x - cx[i], dy = y - cy[i], dz = z - cz[i];
      d[i] = std::sqrt(dx * dx + dy * dy + dz * dz) - rr[i];
    }
    int imin = 0;
    for (int i = 1; i < m; ++i)
      if (d[i] < d[imin]) imin = i;
    const double dmin = d[imin];
    double s = dmin;
    near.clear();
    w.clear();
    if (k > 0) {
      double zsum = 0;
      for (int i = 0; i < m; ++i)
        if (d[i] - dmin <= cutoff) {
          near.push_back(i);
          w.push_back(std::exp(-k * (d[i] - dmin)));
          zsum += w.back();
        }
      s = dmin - std::log(zsum) / k;
      for (double& wi : w) wi /= zsum;
    } else {
      near.push_back(imin);
      w.push_back(1.0);
    }
    total += s * s;
    if (!gradient) continue;
    // d s / d d_i = w_i (softmax weights; one-hot for the exact min);
    // d d_i / d c_i = -(x - c_i) / |x - c_i|, d d_i / d r_i = -1.
    for (size_t j = 0; j < near.size(); ++j) {
      const int i = near[j];
      const double dx = x - cx[i], dy = y - cy[i], dz = z - cz[i];
      const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double g = 2.0 * s * w[j];
      double* gi = gradient->data() + 4 * i;
      if (len > 0) {
        gi[0] -= g * dx / len;
        gi[1] -= g * dy / len;
        gi[2] -= g * dz / len;
      }
      gi[3] -= g;
    }
  }
  if (gradient)
    for (double& g : *gradient) g /= n;
  return total / n;
}

}  // namespace shapefit
