// Closed-form test shapes as meshes, and an independent divergence-theorem volume.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "meshio/Mesh.h"

namespace testshapes {

// Axis-aligned box [0,a]x[0,b]x[0,c], outward.
inline meshio::Mesh box(double a, double b, double c) {
  meshio::Mesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << (i & 1 ? a : 0), (i & 2 ? b : 0), (i & 4 ? c : 0);
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3,  // z = 0
      4, 5, 6, 5, 7, 6,     // z = c
      0, 1, 4, 1, 5, 4,     // y = 0
      2, 6, 3, 3, 6, 7,     // y = b
      0, 4, 2, 2, 4, 6,     // x = 0
      1, 3, 5, 3, 7, 5;     // x = a
  return m;
}

// Regular tetrahedron of edge a, outward.
inline meshio::Mesh regular_tetrahedron(double a) {
  meshio::Mesh m;
  const double s = a / (2.0 * std::sqrt(2.0));
  m.V.resize(4, 3);
  m.V << s, s, s, s, -s, -s, -s, s, -s, -s, -s, s;
  m.F.resize(4, 3);
  m.F << 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2;
  return m;
}

// Octahedron |x| + |y| + |z| <= a.
inline meshio::Mesh octahedron(double a) {
  meshio::Mesh m;
  m.V.resize(6, 3);
  m.V << a, 0, 0, -a, 0, 0, 0, a, 0, 0, -a, 0, 0, 0, a, 0, 0, -a;
  m.F.resize(8, 3);
  m.F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  return m;
}

// Icosphere: icosahedron subdivided `level` times, vertices on the sphere of radius r.
inline meshio::Mesh icosphere(double r, int level) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> g;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f = g;
  }
  meshio::Mesh m;
  m.V.resize(static_cast<int>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.V.row(i) = r * v[i];
  m.F.resize(static_cast<int>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) m.F.row(i) = f[i];
  return m;
}

// Smallest distance from the origin to a face plane: the radius of the largest ball about the
// origin inside a convex mesh that contains the origin.
inline double inscribed_radius(const meshio::Mesh& m) {
  double r = INFINITY;
  for (int f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    r = std::min(r, std::abs(n.dot(a)));
  }
  return r;
}

// Independent volume: the divergence theorem with F = (x, 0, 0), V = sum over faces of
// (mean x of the face) * (n_x * area) -- a different formula from the tetrahedron sum.
inline double divergence_volume(const meshio::Mesh& m) {
  long double v = 0;
  const double x0 = m.V.col(0).mean();  // shift: keeps far-from-origin scans from cancelling
  for (int f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const Eigen::Vector3d an = 0.5 * (b - a).cross(c - a);  // area-weighted normal
    v += static_cast<long double>((a.x() + b.x() + c.x()) / 3.0 - x0) * an.x();
  }
  return static_cast<double>(v);
}

inline meshio::Mesh transformed(const meshio::Mesh& m, const Eigen::Matrix3d& R,
                                const Eigen::Vector3d& t) {
  meshio::Mesh o = m;
  for (int i = 0; i < o.V.rows(); ++i) o.V.row(i) = (R * m.V.row(i).transpose() + t).transpose();
  return o;
}

}  // namespace testshapes
