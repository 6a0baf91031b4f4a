#include "shapefit/surface_objective.h"

#include <gtest/gtest.h>

#include "support/shapes.h"

namespace {
std::vector<clumplib::Sphere> two() {
  return {{Eigen::Vector3d(0.002, 0.001, -0.001), 0.009},
          {Eigen::Vector3d(-0.004, 0.0, 0.002), 0.007}};
}
}  // namespace

TEST(SurfaceObjective, VerticesOnASpheresSurfaceScoreZero) {
  const meshio::Mesh s = testshapes::icosphere(0.01, 2);
  EXPECT_NEAR(shapefit::surface_objective(s.V, {{Eigen::Vector3d::Zero(), 0.01}}, 0.0), 0.0, 1e-20);
}

TEST(SurfaceObjective, ExactMinIsTheSquaredDistanceToTheUnionSurface) {
  meshio::Vertices v(2, 3);
  v << 0.03, 0, 0, 0, 0, 0;  // 2 cm outside; at the centre, 1 cm deep
  const double f = shapefit::surface_objective(v, {{Eigen::Vector3d::Zero(), 0.01}}, 0.0);
  EXPECT_NEAR(f, (0.02 * 0.02 + 0.01 * 0.01) / 2, 1e-15);
}

TEST(SurfaceObjective, AnalyticGradientMatchesFiniteDifferences) {
  const meshio::Mesh s = testshapes::icosphere(0.011, 2);
  for (double k : {0.0, 500.0, 5000.0}) {
    SCOPED_TRACE(k);
    auto sp = two();
    std::vector<double> g;
    shapefit::surface_objective(s.V, sp, k, &g);
    for (int i = 0; i < 2; ++i)
      for (int d = 0; d < 4; ++d) {
        const double h = 1e-7;
        auto a = sp, b = sp;
        if (d < 3) {
          a[i].centre_m[d] += h;
          b[i].centre_m[d] -= h;
        } else {
          a[i].radius_m += h;
          b[i].radius_m -= h;
        }
        const double fd =
            (shapefit::surface_objective(s.V, a, k) - shapefit::surface_objective(s.V, b, k)) /
            (2 * h);
        EXPECT_NEAR(g[4 * i + d], fd, 1e-6 * std::max(1.0, std::abs(fd)) + 1e-9);
      }
  }
}

TEST(SurfaceObjective, SoftMinApproachesTheExactMinAsItSharpens) {
  const meshio::Mesh s = testshapes::icosphere(0.011, 2);
  const double exact = shapefit::surface_objective(s.V, two(), 0.0);
  EXPECT_NEAR(shapefit::surface_objective(s.V, two(), 1e6), exact, 1e-3 * exact);
}
