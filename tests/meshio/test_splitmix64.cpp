#include "meshio/splitmix64.h"

#include <gtest/gtest.h>

TEST(SplitMix64, FromSeedZeroItGivesTheReferenceAlgorithmsPublishedOutputs) {
  // Vigna's splitmix64.c (the finaliser of Steele, Lea & Flood 2014), seed 0: the numbers every
  // machine must give, so that a seeded rock or clump start is the same everywhere.
  meshio::SplitMix64 g{0};
  for (uint64_t want : {0xE220A8397B1DCDAFull, 0x6E789E6AA1B965F4ull, 0x06C45D188009454Full,
                        0xF88BB8A8724C81ECull, 0x1B39896A51A8749Bull})
    EXPECT_EQ(g.next(), want);
}

TEST(SplitMix64, UniformsFillTheUnitIntervalAndNormalsHaveMeanZeroAndVarianceOne) {
  // 200,000 draws: the mean of a uniform is 1/2 (standard error 0.00065), its variance 1/12; a
  // normal's mean 0 (standard error 0.0022) and variance 1 (standard error 0.0032).
  const int n = 200000;
  meshio::SplitMix64 g{12345};
  double lo = 1, hi = 0, s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = g.uniform();
    lo = std::min(lo, u), hi = std::max(hi, u);
    s += u, s2 += u * u;
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_NEAR(s / n, 0.5, 0.003);
  EXPECT_NEAR(s2 / n - (s / n) * (s / n), 1.0 / 12, 0.001);
  double z = 0, z2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = g.normal();
    ASSERT_TRUE(std::isfinite(x));
    z += x, z2 += x * x;
  }
  EXPECT_NEAR(z / n, 0.0, 0.01);
  EXPECT_NEAR(z2 / n, 1.0, 0.015);
}
