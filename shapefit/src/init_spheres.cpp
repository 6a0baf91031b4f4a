#include "shapefit/init_spheres.h"

#include "meshio/splitmix64.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace shapefit {
namespace {

struct InteriorVoxel {
  Eigen::Vector3d centre;
  double depth;  // distance to the surface, > 0
};

std::vector<InteriorVoxel> interior_voxels(const MeshDistance& dist) {
  std::vector<InteriorVoxel> out;
  dist.for_each_interior_voxel([&](const Eigen::Vector3d& c, double depth) {
    out.push_back({c, depth});
  });
  // Grid iteration order is deterministic, but sort anyway so ties break the same way always.
  std::sort(out.begin(), out.end(), [](const InteriorVoxel& a, const InteriorVoxel& b) {
    return std::lexicographical_compare(a.centre.data(), a.centre.data() + 3, b.centre.data(),
                                        b.centre.data() + 3);
  });
  return out;
}

}  // namespace

InitMethod parse_init_method(const std::string& name) {
  if (name == "random") return InitMethod::random;
  if (name == "distance") return InitMethod::distance;
  throw std::invalid_argument("unknown init method '" + name + "' (use random or distance)");
}

std::string init_method_name(InitMethod m) {
  return m == InitMethod::random ? "random" : "distance";
}

std::vector<clumplib::Sphere> init_spheres(const MeshDistance& dist, int n, const InitOptions& o) {
  if (n < 1) throw std::invalid_argument("a clump needs at least one sphere");
  const double h = dist.voxel_m();
  std::vector<InteriorVoxel> vox = interior_voxels(dist);
  if (vox.empty()) throw std::invalid_argument("the mesh has no interior at this resolution");
  std::vector<clumplib::Sphere> out;
  if (o.method == InitMethod::random) {
    // Seeded uniform centres in the interior voxels' cells, each sphere the largest there.
    meshio::SplitMix64 rng{o.seed};
    for (int i = 0; i < n; ++i) {
      const InteriorVoxel& v = vox[rng.next() % vox.size()];
      const Eigen::Vector3d jitter(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5);
      const Eigen::Vector3d c = v.centre + h * jitter;
      const double depth = -dist.at(c);
      out.push_back({c, std::max(depth, 0.5 * h)});
    }
    return out;
  }
  // Distance transform: D(y) = min(depth(y), min_j |y - c_j| - f r_j) is the exact distance from y
  // to the surface or to a carved ball, so no field has to be recomputed after a carve.
  std::vector<double> D(vox.size());
  for (size_t k = 0; k < vox.size(); ++k) D[k] = vox[k].depth;
  double f = o.carve_fraction;
  for (int i = 0; i < n; ++i) {
    size_t best = std::max_element(D.begin(), D.end()) - D.begin();
    if (D[best] <= 0.5 * h) {
      // Everything carved: allow more overlap and carve again from the surface distance.
      f *= 0.5;
      for (size_t k = 0; k < vox.size(); ++k) {
        D[k] = vox[k].depth;
        for (const auto& s : out)
          D[k] = std::min(D[k], (vox[k].centre - s.centre_m).norm() - f * s.radius_m);
      }
      best = std::max_element(D.begin(), D.end()) - D.begin();
    }
    const clumplib::Sphere s{vox[best].centre, vox[best].depth};
    out.push_back(s);
    for (size_t k = 0; k < vox.size(); ++k)
      D[k] = std::min(D[k], (vox[k].centre - s.centre_m).norm() - f * s.radius_m);
  }
  return out;
}

}  // namespace shapefit
