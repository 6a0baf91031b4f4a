// The packing sample the fill reads its central bulk density and density profile from
// (dem/src/experiments/lab.h: sample_packing), against a closed form and a brute-force search.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem_support.h"
#include "experiments/lab.h"

namespace {

constexpr double kDensity = 2610;

dem::Properties properties() {
  dem::Properties p;
  p.contact =
      dem::ContactLaw::from_params(testdem::contact({{"normal", "linear"}, {"kn_N_m", 1e5}}));
  return p;
}

// Adds a lone sphere to the run as a poured clump (its union volume is its own).
void pour_sphere(dem::lab::Run& run, const Eigen::Vector3d& x, double r) {
  run.bodies.push_back(
      run.world.add_body(dem::sphere_body({{Eigen::Vector3d::Zero(), r}}, kDensity, x)));
  run.templates.push_back(0);
  run.union_volume_m3.push_back(4.0 / 3.0 * M_PI * r * r * r);
}

}  // namespace

TEST(PackingSample, TouchingSpheresOnACubicLatticeFillPiOverSixOfSpace) {
  // Spheres of radius r at the centres of cubes of side 2r: each cube holds one sphere's volume,
  // (4/3) pi r^3 of (2r)^3, a solid fraction of pi / 6; the bulk density is that times the particle
  // density. A region of 4 x 4 x 4 cubes sampled on 61^3 points gives it to within the grid's
  // error (0.0007 for this grid, by the same count in a separate script; a grid of 64, in step with
  // the lattice, is 0.0077 off).
  dem::lab::Run run(properties());
  const double r = 0.01, L = 8 * r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        pour_sphere(run, r * Eigen::Vector3d(2 * i + 1, 2 * j + 1, 2 * k + 1), r);
  run.world.prepare();
  const dem::lab::Packing p =
      dem::lab::sample_packing(run, Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(L), 61);
  EXPECT_NEAR(p.solid_fraction, M_PI / 6, 0.003);
  EXPECT_NEAR(p.bulk_density_kg_m3, kDensity * p.solid_fraction, 1e-9 * kDensity);
  // The upper half of a region twice as high is empty: half the fraction (on twice the points
  // across, so as many along its height per sphere).
  const dem::lab::Packing tall =
      dem::lab::sample_packing(run, Eigen::Vector3d::Zero(), Eigen::Vector3d(L, L, 2 * L), 122);
  EXPECT_NEAR(tall.solid_fraction, M_PI / 12, 0.003);
}

TEST(PackingSample, EveryGridPointInsideASphereIsFoundAsABruteForceSearchFindsIt) {
  // Spheres of mixed sizes at random, overlapping one another and sticking out of the region,
  // and tiny ones in a region far larger than they are (where the cells are made larger than a
  // sphere so that the region has at most 64 across): the solid points are exactly those a
  // search over every sphere finds.
  for (const auto& [rmax, count] : {std::pair{0.012, 400}, std::pair{0.0009, 3000}}) {
    dem::lab::Run run(properties());
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    const Eigen::Vector3d lo(0.01, -0.02, 0.0), hi(0.11, 0.07, 0.13);
    for (int n = 0; n < count; ++n) {
      const Eigen::Vector3d x = lo - Eigen::Vector3d::Constant(0.01) +
                                (hi - lo + Eigen::Vector3d::Constant(0.02))
                                    .cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
      pour_sphere(run, x, rmax * (0.3 + 0.7 * u(rng)));
    }
    run.world.prepare();
    const int N = 40;
    const dem::lab::Packing p = dem::lab::sample_packing(run, lo, hi, N);
    const dem::World& w = run.world;
    int64_t solid = 0;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j)
        for (int l = 0; l < N; ++l) {
          const Eigen::Vector3d q = lo + Eigen::Vector3d((i + 0.5) / N * (hi.x() - lo.x()),
                                                         (j + 0.5) / N * (hi.y() - lo.y()),
                                                         (l + 0.5) / N * (hi.z() - lo.z()));
          for (size_t k = 0; k < w.sphere_count(); ++k)
            if ((w.sphere_position(k) - q).squaredNorm() <
                w.sphere_radius(k) * w.sphere_radius(k)) {
              ++solid;
              break;
            }
        }
    EXPECT_GT(solid, 0) << rmax;
    EXPECT_EQ(p.solid_fraction, static_cast<double>(solid) / (N * N * N)) << rmax;
    // One density for all, so whichever sphere holds a point, it carries the same.
    EXPECT_NEAR(p.bulk_density_kg_m3, kDensity * p.solid_fraction, 1e-9 * kDensity) << rmax;
  }
}
