#include "shapefit/shape_descriptors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "meshio/mass_properties.h"
#include "support/shapes.h"

namespace {
shapefit::ShapeDescriptors describe(const meshio::Mesh& m) {
  return shapefit::shape_descriptors(m, meshio::mass_properties(m));
}
meshio::Mesh ellipsoid(double a, double b, double c) {
  return testshapes::transformed(testshapes::icosphere(1.0, 4),
                                 Eigen::Vector3d(a, b, c).asDiagonal(), Eigen::Vector3d::Zero());
}
}  // namespace

TEST(ShapeDescriptors, BoxesOfClearAxisRatiosLandInTheirClass) {
  EXPECT_EQ(describe(testshapes::box(1, 0.9, 0.8)).shape_class, shapefit::ShapeClass::equant);
  EXPECT_EQ(describe(testshapes::box(1, 0.4, 0.35)).shape_class, shapefit::ShapeClass::long_);
  EXPECT_EQ(describe(testshapes::box(1, 0.9, 0.3)).shape_class, shapefit::ShapeClass::flat);
  EXPECT_EQ(describe(testshapes::box(1, 0.5, 0.2)).shape_class, shapefit::ShapeClass::intermediate);
}

TEST(ShapeDescriptors, EllipsoidsOfClearAxisRatiosLandInTheirClass) {
  EXPECT_EQ(describe(ellipsoid(1, 0.85, 0.8)).shape_class, shapefit::ShapeClass::equant);
  EXPECT_EQ(describe(ellipsoid(1, 0.45, 0.4)).shape_class, shapefit::ShapeClass::long_);
  EXPECT_EQ(describe(ellipsoid(1, 0.9, 0.35)).shape_class, shapefit::ShapeClass::flat);
  EXPECT_EQ(describe(ellipsoid(1, 0.5, 0.2)).shape_class, shapefit::ShapeClass::intermediate);
}

TEST(ShapeDescriptors, BoxRatiosAreEdgeRatios) {
  const auto d = describe(testshapes::box(0.4, 0.2, 0.05));
  EXPECT_NEAR(d.elongation, 0.5, 1e-12);
  EXPECT_NEAR(d.flatness, 0.25, 1e-12);
  EXPECT_NEAR(d.convexity, 1.0, 1e-12);
}

// Wadell sphericity of a cube is (pi/6)^(1/3) = 0.806; of a fine sphere mesh, 1 to O(h^2).
TEST(ShapeDescriptors, WadellSphericityOfCubeAndSphere) {
  EXPECT_NEAR(describe(testshapes::box(1, 1, 1)).sphericity, std::cbrt(M_PI / 6), 1e-12);
  EXPECT_NEAR(describe(testshapes::icosphere(1, 5)).sphericity, 1.0, 1e-3);
}

TEST(ShapeDescriptors, ConvexityOfAnLShapedSolidIsItsVolumeOverItsHullVolume) {
  // Two unit cubes side by side on a 2x1 base plus one on top: an L of volume 3 whose hull is a
  // prism of volume 3.5 (the 2 x 2 x 1 box less a half cube).
  meshio::Mesh m;
  m.V.resize(12, 3);
  m.V << 0, 0, 0, 2, 0, 0, 2, 0, 1, 1, 0, 1, 1, 0, 2, 0, 0, 2, 0, 1, 0, 2, 1, 0, 2, 1, 1, 1, 1, 1,
      1, 1, 2, 0, 1, 2;
  // L-shaped profile in the xz-plane (6 corners at y = 0 and y = 1), extruded along y.
  std::vector<Eigen::Vector3i> f;
  auto quad = [&](int a, int b, int c, int d) {
    f.push_back({a, b, c});
    f.push_back({a, c, d});
  };
  // front (y=0) profile 0-1-2-3-4-5 seen from -y: triangulate the L as a fan from 0 and 3.
  f.push_back({0, 1, 2});
  f.push_back({0, 2, 3});
  f.push_back({0, 3, 4});
  f.push_back({0, 4, 5});
  f.push_back({6, 8, 7});
  f.push_back({6, 9, 8});
  f.push_back({6, 10, 9});
  f.push_back({6, 11, 10});
  quad(0, 6, 7, 1);
  quad(1, 7, 8, 2);
  quad(2, 8, 9, 3);
  quad(3, 9, 10, 4);
  quad(4, 10, 11, 5);
  quad(5, 11, 6, 0);
  m.F.resize(static_cast<int>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) m.F.row(i) = f[i];
  const auto mp = meshio::mass_properties(m);
  ASSERT_NEAR(std::abs(mp.volume_m3), 3.0, 1e-12);
  EXPECT_NEAR(shapefit::shape_descriptors(m, mp).convexity, 3.0 / 3.5, 1e-12);
}

// The convex hull's volume is a property of the point set: listing the same mesh's vertices and
// faces in another order gives the same convexity to the last bit (the hull comes out of CGAL in
// an order that depends on memory addresses, so the volume is summed in a canonical order).
TEST(ShapeDescriptors, ConvexityDoesNotDependOnTheOrderOfTheMeshVerticesAndFaces) {
  const meshio::Mesh m = ellipsoid(1, 0.6, 0.45);
  const meshio::MassProperties mp = meshio::mass_properties(m);
  std::mt19937 rng(5);
  std::vector<int> perm(m.V.rows());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  meshio::Mesh p = m;
  for (int i = 0; i < m.V.rows(); ++i) p.V.row(perm[i]) = m.V.row(i);
  std::vector<int> order(m.F.rows());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  for (int f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) p.F(f, k) = perm[m.F(order[f], k)];
  const double a = shapefit::shape_descriptors(m, mp).convexity,
               b = shapefit::shape_descriptors(p, mp).convexity;
  EXPECT_EQ(a, b);
  EXPECT_NEAR(a, 1.0, 1e-12) << "an ellipsoid's mesh is its own hull";
}
