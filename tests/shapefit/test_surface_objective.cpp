#include "shapefit/surface_objective.h"

#include <gtest/gtest.h>

#include "meshio/splitmix64.h"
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

TEST(SurfaceObjective, ReusedNearSphereListsGiveTheSameObjectiveAndGradientBitForBit) {
  const meshio::Mesh s = testshapes::icosphere(0.01, 3);
  meshio::SplitMix64 rng{7};
  std::vector<clumplib::Sphere> sp;
  for (int i = 0; i < 40; ++i)
    sp.push_back(
        {0.008 * Eigen::Vector3d(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5),
         0.001 + 0.003 * rng.uniform()});
  // Sharpness as the fit's rounds use it: 20 to 1280 per equivalent diameter (here 0.02 m).
  for (double k : {1e3, 1.6e4, 6.4e4}) {
    SCOPED_TRACE(k);
    shapefit::NearSpheres lists;
    int calls = 0;
    for (int step = 0; step < 30; ++step, ++calls) {
      // Mostly small moves (the lists hold), now and then a large one (they are renewed).
      const double size = step % 10 == 9 ? 2e-3 : 2e-5;
      for (auto& x : sp) {
        x.centre_m +=
            size * Eigen::Vector3d(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5);
        x.radius_m = std::max(5e-4, x.radius_m + size * (rng.uniform() - 0.5));
      }
      std::vector<double> g_full, g_list;
      const double f_full = shapefit::surface_objective(s.V, sp, k, &g_full);
      const double f_list = shapefit::surface_objective(s.V, sp, k, &g_list, &lists);
      ASSERT_EQ(f_full, f_list);
      ASSERT_EQ(g_full, g_list);
    }
    EXPECT_LT(lists.rebuilds, calls / 2);
    if (k > 1e4) {
      EXPECT_LT(lists.index.size(), 40u * s.V.rows() / 2) << "the lists leave far spheres out";
    }
  }
}

TEST(SurfaceObjective, SoftMinIsMinusLogSumExpOfTheSphereDistances) {
  // Independent: the definition, with the library's exp, at each vertex.
  const meshio::Mesh s = testshapes::icosphere(0.01, 2);
  const std::vector<clumplib::Sphere> sp = {{Eigen::Vector3d(0.002, 0, 0), 0.007},
                                            {Eigen::Vector3d(-0.003, 0.002, 0), 0.006},
                                            {Eigen::Vector3d(0, -0.004, 0.003), 0.005}};
  for (double k : {300.0, 3000.0, 30000.0}) {
    double sum = 0;
    for (int p = 0; p < s.V.rows(); ++p) {
      double z = 0;
      for (const auto& b : sp)
        z += std::exp(-k * ((s.V.row(p).transpose() - b.centre_m).norm() - b.radius_m));
      const double soft = -std::log(z) / k;
      sum += soft * soft;
    }
    const double expected = sum / s.V.rows();
    EXPECT_NEAR(shapefit::surface_objective(s.V, sp, k), expected, 1e-12 * expected) << k;
  }
}

namespace shapefit {
double surface_objective_baseline(const meshio::Vertices&, const std::vector<clumplib::Sphere>&,
                                  double, std::vector<double>*, NearSpheres*);
}

TEST(SurfaceObjective, TheCloneThisMachineRunsGivesTheBaselinesBitsSoFitsRepeatAcrossMachines) {
  // Spheres of several sizes through and around an icosphere: vertex lists long and short, with
  // lists and without, exact and soft, so that every loop runs with every remainder.
  const meshio::Mesh s = testshapes::icosphere(0.01, 3);
  meshio::SplitMix64 rng{11};
  for (int m : {1, 3, 10, 37}) {
    std::vector<clumplib::Sphere> sp;
    for (int i = 0; i < m; ++i)
      sp.push_back({Eigen::Vector3d(0.016 * (rng.uniform() - 0.5), 0.016 * (rng.uniform() - 0.5),
                                    0.016 * (rng.uniform() - 0.5)),
                    0.001 + 0.006 * rng.uniform()});
    for (double k : {0.0, 200.0, 3000.0, 60000.0})
      for (bool with_lists : {false, true}) {
        SCOPED_TRACE(::testing::Message() << "m " << m << " k " << k << " lists " << with_lists);
        shapefit::NearSpheres a, b;
        std::vector<double> ga, gb;
        const double fa = shapefit::surface_objective(s.V, sp, k, &ga, with_lists ? &a : nullptr);
        const double fb =
            shapefit::surface_objective_baseline(s.V, sp, k, &gb, with_lists ? &b : nullptr);
        EXPECT_EQ(fa, fb);
        EXPECT_EQ(ga, gb);
      }
  }
}
