#include "shapefit/fit_clump.h"

#include <gtest/gtest.h>

#include "meshio/make_rock.h"
#include "meshio/mass_properties.h"
#include "shapefit/union_mesh.h"
#include "support/shapes.h"

namespace {
shapefit::FitOptions opts(int n, uint64_t seed = 1) {
  shapefit::FitOptions o;
  o.spheres = n;
  o.init.seed = seed;
  return o;
}
}  // namespace

TEST(FitClump, SphereMeshFitsWithOneSphereToUnderHalfAPercentVolumeError) {
  const meshio::Mesh s = testshapes::icosphere(0.016, 4);
  const auto r = shapefit::fit_clump(s, opts(1));
  EXPECT_LT(std::abs(r.clump.metrics.volume_error_pct), 0.5);
  EXPECT_NEAR(r.clump.spheres[0].radius_m, 0.016, 0.016 * 0.005);
  EXPECT_LT(r.clump.metrics.rms_surface_distance_m, 1e-4);
}

// Lens of two spheres of radius r at distance d: V = pi (4r + d)(2r - d)^2 / 12, so the union
// is 2 (4/3) pi r^3 - V_lens.
TEST(FitClump, TwoOverlappingSpheresFitWithTwoToTheLensFormulaVolume) {
  const double r = 0.01, d = 0.012;
  const meshio::Mesh m = shapefit::union_mesh(
      {{Eigen::Vector3d(-d / 2, 0, 0), r}, {Eigen::Vector3d(d / 2, 0, 0), r}}, r / 60);
  const double lens = M_PI * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  const double exact = 2 * 4.0 / 3 * M_PI * r * r * r - lens;
  for (auto init : {shapefit::InitMethod::random, shapefit::InitMethod::distance}) {
    auto o = opts(2);
    o.init.method = init;
    const auto f = shapefit::fit_clump(m, o);
    EXPECT_NEAR(f.clump.metrics.union_volume_m3 / exact, 1.0, 0.002)
        << shapefit::init_method_name(init);
  }
}

TEST(FitClump, OptimisedObjectiveNeverEndsAboveItsStart) {
  for (uint64_t seed : {1, 2, 3}) {
    meshio::RockShape shape;
    shape.elongation = 0.5 + 0.1 * seed;
    const meshio::Mesh rock = meshio::make_rock(shape, seed);
    for (int n : {1, 5, 20})
      for (auto init : {shapefit::InitMethod::random, shapefit::InitMethod::distance}) {
        auto o = opts(n, seed);
        o.init.method = init;
        const auto f = shapefit::fit_clump(rock, o);
        EXPECT_LE(f.objective_end_m2, f.objective_start_m2) << n;
      }
  }
}

TEST(FitClump, SameSeedGivesTheSameClump) {
  const meshio::Mesh rock = meshio::make_rock({}, 4);
  const auto a = shapefit::fit_clump(rock, opts(8, 3)), b = shapefit::fit_clump(rock, opts(8, 3));
  ASSERT_EQ(a.clump.spheres.size(), b.clump.spheres.size());
  for (size_t i = 0; i < a.clump.spheres.size(); ++i) {
    EXPECT_EQ(a.clump.spheres[i].centre_m, b.clump.spheres[i].centre_m);
    EXPECT_EQ(a.clump.spheres[i].radius_m, b.clump.spheres[i].radius_m);
  }
}

TEST(FitClump, CentresLieInsideTheMeshAndRadiiArePositive) {
  meshio::RockShape shape;
  shape.elongation = 0.6;
  shape.flatness = 0.45;
  const meshio::Mesh rock = meshio::make_rock(shape, 9);
  const auto f = shapefit::fit_clump(rock, opts(30));
  // Inside: a ray test is independent of the distance grid. Count crossings along +x.
  const meshio::Mesh body = testshapes::transformed(
      rock, f.clump.rotation.transpose(), -f.clump.rotation.transpose() * f.clump.translation_m);
  for (const auto& s : f.clump.spheres) {
    EXPECT_GT(s.radius_m, 0);
    int crossings = 0;
    for (int t = 0; t < body.F.rows(); ++t) {
      const Eigen::Vector3d a = body.V.row(body.F(t, 0)), b = body.V.row(body.F(t, 1)),
                            c = body.V.row(body.F(t, 2));
      // Moller-Trumbore with direction (1, 0.01, 0.003) to avoid edges.
      const Eigen::Vector3d dir(1, 0.0123, 0.00371), e1 = b - a, e2 = c - a, pv = dir.cross(e2);
      const double det = e1.dot(pv);
      if (std::abs(det) < 1e-20) continue;
      const Eigen::Vector3d tv = s.centre_m - a;
      const double u = tv.dot(pv) / det;
      if (u < 0 || u > 1) continue;
      const Eigen::Vector3d qv = tv.cross(e1);
      const double v = dir.dot(qv) / det;
      if (v < 0 || u + v > 1) continue;
      if (e2.dot(qv) / det > 0) ++crossings;
    }
    EXPECT_EQ(crossings % 2, 1) << "centre outside the mesh";
  }
}

// A fit is a shape's, whatever its size: the same rock as a sand grain of a few micrometres or a
// boulder of a kilometre and more gets the same volume error and the same RMS distance relative
// to its size. (NLopt's L-BFGS stops on an absolute gradient norm: the micrometre grain stopped
// after a few steps, at three times the volume error.)
TEST(FitClump, TheSameShapeFitsAlikeAtAMicrometreScaleAndAtAKilometreScale) {
  const meshio::Mesh rock = meshio::make_rock({}, 5);
  const auto base = shapefit::fit_clump(rock, opts(10)).clump.metrics;
  for (double s : {3e-4, 7e4}) {
    SCOPED_TRACE(s);
    meshio::Mesh m = rock;
    m.V *= s;
    const auto f = shapefit::fit_clump(m, opts(10)).clump.metrics;
    EXPECT_NEAR(f.volume_error_pct, base.volume_error_pct, 0.1);
    EXPECT_NEAR(f.missing_volume_pct + f.excess_volume_pct,
                base.missing_volume_pct + base.excess_volume_pct, 0.2);
    EXPECT_NEAR(f.rms_surface_distance_m / (s * base.rms_surface_distance_m), 1.0, 0.01);
  }
}

TEST(FitClump, MissingMinusExcessIsTheNetVolumeError) {
  const meshio::Mesh rock = meshio::make_rock({}, 12);
  const auto m = shapefit::fit_clump(rock, opts(15)).clump.metrics;
  EXPECT_NEAR(m.excess_volume_pct - m.missing_volume_pct, m.volume_error_pct, 0.5);
  EXPECT_GE(m.missing_volume_pct, 0);
  EXPECT_GE(m.excess_volume_pct, 0);
}

TEST(FitClump, ToleranceAddsSpheresUntilMissingPlusExcessIsBelowIt) {
  const meshio::Mesh rock = meshio::make_rock({}, 21);
  shapefit::FitOptions o = opts(1);
  const auto t = shapefit::fit_clump_to_tolerance(rock, 20.0, o);
  ASSERT_TRUE(t.met);
  const auto& m = t.fit.clump.metrics;
  EXPECT_LT(m.missing_volume_pct + m.excess_volume_pct, 20.0);
  EXPECT_GT(t.fit.clump.spheres.size(), 1u);
}

TEST(FitClump, RefusesAbsurdSphereCountsAndDensities) {
  const meshio::Mesh rock = meshio::make_rock({}, 1);
  EXPECT_THROW(shapefit::fit_clump(rock, opts(0)), std::invalid_argument);
  EXPECT_THROW(shapefit::fit_clump(rock, opts(1001)), std::invalid_argument);
  auto o = opts(2);
  o.density_kg_m3 = -1;
  EXPECT_THROW(shapefit::fit_clump(rock, o), std::invalid_argument);
}
