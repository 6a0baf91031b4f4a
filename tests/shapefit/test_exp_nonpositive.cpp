// The fit objective's exponential (shapefit/src/exp_nonpositive.h) against the C library's.
#include "exp_nonpositive.h"

#include <gtest/gtest.h>

#include <cmath>

#include "meshio/splitmix64.h"

namespace {
// Distance from a to b in units in the last place of b.
double ulps(double a, double b) { return std::abs(a - b) / (std::nextafter(b, INFINITY) - b); }
}  // namespace

TEST(ExpNonpositive, WithinTwoUlpOfTheLibraryExpFromMinus700ToZero) {
  meshio::SplitMix64 rng{7};
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    // Half spread over the whole range, half over [-30, 0], where the fit uses it.
    const double x = i % 2 ? -700.0 * rng.uniform() : -30.0 * rng.uniform();
    worst = std::max(worst, ulps(shapefit::exp_nonpositive(x), std::exp(x)));
  }
  // The library's exp is itself within about 0.5 ulp, so 2 ulp of it is 2.5 of the true value.
  EXPECT_LE(worst, 2.0);
}

TEST(ExpNonpositive, IsOneAtZero) {
  EXPECT_EQ(shapefit::exp_nonpositive(0.0), 1.0);
  EXPECT_EQ(shapefit::exp_nonpositive(-0.0), 1.0);
}

TEST(ExpNonpositive, IsMonotoneAcrossTheReductionsSteps) {
  // Either side of x = -(n + 1/2) ln 2, where the reduction's n changes, e^x must not jump.
  for (int n = 0; n < 40; ++n) {
    const double x = -(n + 0.5) * std::log(2.0);
    const double lo = std::nextafter(x, -INFINITY), hi = std::nextafter(x, INFINITY);
    EXPECT_LE(shapefit::exp_nonpositive(lo), shapefit::exp_nonpositive(hi)) << n;
    EXPECT_LE(ulps(shapefit::exp_nonpositive(x), std::exp(x)), 2.0) << n;
  }
}
