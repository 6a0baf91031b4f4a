#include "shapefit/optimise_spheres.h"

#include <gtest/gtest.h>

#include "shapefit/mesh_distance.h"
#include "support/shapes.h"

TEST(OptimiseSpheres, OneSphereStartedOffCentreFindsTheSphereThroughTheVertices) {
  // An icosphere's vertices lie on the sphere of radius 10 mm about the origin: there the
  // objective (mean squared distance of the vertices to the sphere's surface) is zero.
  const double R = 0.01;
  const meshio::Mesh m = testshapes::icosphere(R, 3);
  const shapefit::MeshDistance d(m, R / 25);
  const auto r =
      shapefit::optimise_spheres(m, d, {{Eigen::Vector3d(0.002, -0.001, 0.0015), 0.006}});
  ASSERT_EQ(r.spheres.size(), 1u);
  EXPECT_LT(r.spheres[0].centre_m.norm(), 1e-6);
  EXPECT_NEAR(r.spheres[0].radius_m, R, 1e-6);
  EXPECT_LT(r.objective_end_m2, 1e-6 * r.objective_start_m2);
  EXPECT_GT(r.evaluations, 0);
}

TEST(OptimiseSpheres, CentresStayInsideRadiiStayPositiveAndTheObjectiveNeverRises) {
  // Three spheres of a long box, started badly (one nearly outside, one tiny): whatever the
  // optimiser does, the result is inside, positive and no worse than the start.
  const meshio::Mesh m = testshapes::box(0.04, 0.01, 0.01);
  const shapefit::MeshDistance d(m, 0.0004);
  const std::vector<clumplib::Sphere> start = {{Eigen::Vector3d(0.0005, 0.005, 0.005), 0.0004},
                                               {Eigen::Vector3d(0.02, 0.005, 0.005), 0.004},
                                               {Eigen::Vector3d(0.021, 0.005, 0.005), 1e-5}};
  const auto r = shapefit::optimise_spheres(m, d, start);
  ASSERT_EQ(r.spheres.size(), 3u);
  EXPECT_LE(r.objective_end_m2, r.objective_start_m2);
  for (const auto& s : r.spheres) {
    EXPECT_TRUE(d.inside(s.centre_m));
    EXPECT_GT(s.radius_m, 0);
  }
}
