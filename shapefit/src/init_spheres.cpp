#include "shapefit/init_spheres.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "meshio/splitmix64.h"

namespace shapefit {

InitMethod parse_init_method(const std::string& name) {
  if (name == "random") return InitMethod::random;
  if (name == "distance") return InitMethod::distance;
  throw std::invalid_argument("unknown init method '" + name + "'");
}

std::string init_method_name(InitMethod m) {
  return m == InitMethod::random ? "random" : "distance";
}

std::vector<clumplib::Sphere> init_spheres(const MeshDistance& dist, int n, const InitOptions& o) {
  if (n < 1) throw std::invalid_argument("a clump needs at least one sphere");
  const double h = dist.voxel_m();
  std::vector<clumplib::Sphere> out;
  if (o.method == InitMethod::random) {
    // Seeded centres uniform in the interior (drawn in the bounding box, kept if inside), each
    // sphere the largest there: its radius the exact distance to the surface.
    meshio::SplitMix64 rng{o.seed};
    const Eigen::Vector3d lo = dist.lower_m(), ext = dist.upper_m() - lo;
    for (long tries = 0; static_cast<int>(out.size()) < n; ++tries) {
      if (tries > 1000L * n + 100000)
        throw std::invalid_argument("the mesh has no interior (no inside point was found)");
      const Eigen::Vector3d c =
          lo + ext.cwiseProduct(Eigen::Vector3d(rng.uniform(), rng.uniform(), rng.uniform()));
      if (!dist.inside(c)) continue;
      out.push_back({c, std::max(dist.surface_distance(c), 0.5 * h)});
    }
    return out;
  }
  const std::vector<InteriorVoxel> vox = dist.interior_voxels();
  if (vox.empty()) throw std::invalid_argument("the mesh has no interior at this resolution");
  // Distance transform: D(y) = min(depth(y), min_j |y - c_j| - f r_j) is the exact distance from y
  // to the surface or to a carved ball, so no field has to be recomputed after a carve.
  std::vector<double> D(vox.size());
  for (size_t k = 0; k < vox.size(); ++k) D[k] = vox[k].depth_m;
  double f = o.carve_fraction;
  for (int i = 0; i < n; ++i) {
    size_t best = std::max_element(D.begin(), D.end()) - D.begin();
    if (D[best] <= 0.5 * h) {
      // Everything carved: allow more overlap and carve again from the surface distance.
      f *= 0.5;
      for (size_t k = 0; k < vox.size(); ++k) {
        D[k] = vox[k].depth_m;
        for (const auto& s : out)
          D[k] = std::min(D[k], (vox[k].centre_m - s.centre_m).norm() - f * s.radius_m);
      }
      best = std::max_element(D.begin(), D.end()) - D.begin();
    }
    const clumplib::Sphere s{vox[best].centre_m, vox[best].depth_m};
    out.push_back(s);
    for (size_t k = 0; k < vox.size(); ++k)
      D[k] = std::min(D[k], (vox[k].centre_m - s.centre_m).norm() - f * s.radius_m);
  }
  return out;
}

}  // namespace shapefit
