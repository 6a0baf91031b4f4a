#include "meshio/oriented_bounding_box.h"

#include <CGAL/Aff_transformation_3.h>
#include <CGAL/optimal_bounding_box.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <vector>

#include "cgal_mesh.h"

namespace meshio {

OrientedBox oriented_bounding_box(const Mesh& mesh) {
  OrientedBox box;
  if (mesh.V.rows() == 0) return box;
  std::vector<detail::Point> pts;
  pts.reserve(mesh.V.rows());
  for (int i = 0; i < mesh.V.rows(); ++i)
    pts.emplace_back(mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));
  // The transformation maps the optimal box to an axis-aligned one; its rotation rows are the
  // box axes in world coordinates. Fixed seed: the optimiser is a randomised evolution.
  CGAL::Aff_transformation_3<detail::Kernel> xf;
  CGAL::oriented_bounding_box(pts, xf, CGAL::parameters::random_seed(1));
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = CGAL::to_double(xf.m(i, j));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (int i = 0; i < mesh.V.rows(); ++i) {
    const Eigen::Vector3d q = R * mesh.V.row(i).transpose();
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3d dims = hi - lo;
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return dims[a] > dims[b]; });
  for (int k = 0; k < 3; ++k) {
    box.dims_m[k] = dims[order[k]];
    box.axes.col(k) = R.row(order[k]).transpose().normalized();
  }
  if (box.axes.determinant() < 0) box.axes.col(2) *= -1.0;
  box.centre_m = R.transpose() * (0.5 * (lo + hi));
  return box;
}

}  // namespace meshio
