#include "meshio/weld_vertices.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <vector>

namespace meshio {
namespace {

struct KeyHash {
  size_t operator()(const std::array<int64_t, 3>& k) const {
    uint64_t h = 1469598103934665603ull;
    for (int64_t v : k) h = (h ^ static_cast<uint64_t>(v)) * 1099511628211ull;
    return static_cast<size_t>(h);
  }
};
struct ExactHash {
  size_t operator()(const std::array<double, 3>& k) const {
    uint64_t h = 1469598103934665603ull;
    for (double v : k) {
      if (v == 0.0) v = 0.0;  // -0 and +0 are the same point
      uint64_t bits;
      static_assert(sizeof bits == sizeof v, "double is 64 bits");
      std::memcpy(&bits, &v, sizeof bits);
      h = (h ^ bits) * 1099511628211ull;
    }
    return static_cast<size_t>(h);
  }
};

}  // namespace

Mesh weld_vertices(const Mesh& mesh, double tolerance_m) {
  const int n = static_cast<int>(mesh.V.rows());
  std::vector<int> map(n, -1);
  std::vector<int> first;  // representative input vertex of each output vertex
  first.reserve(n);
  if (tolerance_m <= 0.0) {
    std::unordered_map<std::array<double, 3>, int, ExactHash> seen;
    seen.reserve(n);
    for (int i = 0; i < n; ++i) {
      std::array<double, 3> k{mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2)};
      for (double& v : k)
        if (v == 0.0) v = 0.0;
      auto [it, inserted] = seen.emplace(k, static_cast<int>(first.size()));
      if (inserted) first.push_back(i);
      map[i] = it->second;
    }
  } else {
    // Grid hashing with cell = tolerance: a match is in one of the 27 cells around a point.
    std::unordered_map<std::array<int64_t, 3>, std::vector<int>, KeyHash> grid;
    const double t2 = tolerance_m * tolerance_m;
    for (int i = 0; i < n; ++i) {
      std::array<int64_t, 3> c;
      for (int d = 0; d < 3; ++d)
        c[d] = static_cast<int64_t>(std::floor(mesh.V(i, d) / tolerance_m));
      int found = -1;
      for (int dx = -1; dx <= 1 && found < 0; ++dx)
        for (int dy = -1; dy <= 1 && found < 0; ++dy)
          for (int dz = -1; dz <= 1 && found < 0; ++dz) {
            auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (int o : it->second)
              if ((mesh.V.row(first[o]) - mesh.V.row(i)).squaredNorm() <= t2) {
                found = o;
                break;
              }
          }
      if (found < 0) {
        found = static_cast<int>(first.size());
        first.push_back(i);
        grid[c].push_back(found);
      }
      map[i] = found;
    }
  }
  // Keep only vertices some face uses, in order of first use.
  std::vector<int> used(first.size(), -1);
  Mesh out;
  out.F.resize(mesh.F.rows(), 3);
  std::vector<int> keep;
  for (int f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      int w = map[mesh.F(f, k)];
      if (used[w] < 0) {
        used[w] = static_cast<int>(keep.size());
        keep.push_back(first[w]);
      }
      out.F(f, k) = used[w];
    }
  out.V.resize(static_cast<int>(keep.size()), 3);
  for (size_t i = 0; i < keep.size(); ++i) out.V.row(i) = mesh.V.row(keep[i]);
  return out;
}

}  // namespace meshio
