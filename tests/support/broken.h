// Broken variants of the test cube: each has exactly one defect.
#pragma once
#include "support/shapes.h"

namespace testshapes {

inline meshio::Mesh drop_face(meshio::Mesh m, int f) {
  meshio::Mesh o = m;
  o.F.resize(m.F.rows() - 1, 3);
  for (int i = 0, j = 0; i < m.F.rows(); ++i)
    if (i != f) o.F.row(j++) = m.F.row(i);
  return o;
}
inline meshio::Mesh flip_face(meshio::Mesh m, int f) {
  std::swap(m.F(f, 1), m.F(f, 2));
  return m;
}
inline meshio::Mesh inside_out(meshio::Mesh m) {
  for (int f = 0; f < m.F.rows(); ++f) std::swap(m.F(f, 1), m.F(f, 2));
  return m;
}
inline meshio::Mesh join(const meshio::Mesh& a, const meshio::Mesh& b) {
  meshio::Mesh o;
  o.V.resize(a.V.rows() + b.V.rows(), 3);
  o.V << a.V, b.V;
  o.F.resize(a.F.rows() + b.F.rows(), 3);
  o.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return o;
}
// Two triangles back to back: closed and oriented, but enclosing nothing.
inline meshio::Mesh flat_sheet() {
  meshio::Mesh m;
  m.V.resize(3, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 1;
  return m;
}
// Two cubes sharing one edge (vertices 1 and 5 of the first, welded): that edge has 4 faces.
inline meshio::Mesh cubes_sharing_an_edge() {
  meshio::Mesh a = box(1, 1, 1);
  meshio::Mesh b =
      transformed(box(1, 1, 1), Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, -1, 0));
  meshio::Mesh j = join(a, b);
  // b's vertex (1,0,z) is b's corner index 2 (x=0,y=1 in b's frame): weld them to a's 1 and 5.
  for (int f = 0; f < j.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      if (j.F(f, k) == 8 + 2) j.F(f, k) = 1;
      if (j.F(f, k) == 8 + 6) j.F(f, k) = 5;
    }
  return j;
}

}  // namespace testshapes
