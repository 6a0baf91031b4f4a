#include "meshio/subdivide_mesh.h"

#include <map>
#include <utility>
#include <vector>

namespace meshio {
namespace {

Mesh subdivide_once(const Mesh& m) {
  std::map<std::pair<int, int>, int> mid;
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < m.V.rows(); ++i) v.push_back(m.V.row(i).transpose());
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    v.push_back(0.5 * (v[a] + v[b]));
    return mid[key] = static_cast<int>(v.size()) - 1;
  };
  Mesh o;
  o.F.resize(4 * m.F.rows(), 3);
  for (int f = 0; f < m.F.rows(); ++f) {
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    o.F.row(4 * f) << a, ab, ca;
    o.F.row(4 * f + 1) << b, bc, ab;
    o.F.row(4 * f + 2) << c, ca, bc;
    o.F.row(4 * f + 3) << ab, bc, ca;
  }
  o.V.resize(static_cast<int>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) o.V.row(i) = v[i].transpose();
  return o;
}

}  // namespace

Mesh subdivide_mesh(const Mesh& mesh, int levels) {
  Mesh m = mesh;
  for (int k = 0; k < levels; ++k) m = subdivide_once(m);
  return m;
}

}  // namespace meshio
