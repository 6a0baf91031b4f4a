// The fit objective's exponential (shapefit/src/exp_nonpositive.h) against the C library's and
// against a long-double reference.
#include "exp_nonpositive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "meshio/splitmix64.h"

namespace {

// Distance from a to b in units in the last place of b.
double ulps(long double a, double b) {
  return static_cast<double>(std::abs(a - b) / (std::nextafter(b, INFINITY) - b));
}

uint64_t bits(double x) { return __builtin_bit_cast(uint64_t, x); }

// Half the points spread over the whole domain, half over [-30, 0], where the fit uses it.
double sample(meshio::SplitMix64& rng, int i) {
  return i % 2 ? -512.0 * rng.uniform() : -30.0 * rng.uniform();
}

}  // namespace

// glibc picks its exp built with fused multiply-adds on processors with FMA and AVX2; that build
// rounds as this one does. Elsewhere the library's own rounding differs in about 1 point in 1400
// (by an ulp), so there the test asks for 1 ulp.
TEST(ExpNonpositive, GivesTheCLibrarysBitsFromMinus512ToZeroWhereItsExpUsesFma) {
  const bool fma = __builtin_cpu_supports("fma") && __builtin_cpu_supports("avx2");
  meshio::SplitMix64 rng{7};
  int differ = 0;
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    const double x = sample(rng, i);
    const double ours = shapefit::exp_nonpositive(x), lib = std::exp(x);
    differ += bits(ours) != bits(lib);
    worst = std::max(worst, ulps(ours, lib));
  }
  if (fma)
    EXPECT_EQ(differ, 0);
  else
    EXPECT_LE(worst, 1.0);
}

// The algorithm's stated bound is 0.509 ulp of the true value (0.511 without fusing);
// long double's 64-bit significand is a reference 2^11 times finer than the result.
TEST(ExpNonpositive, IsWithinHalfAnUlpAndABitOfTheTrueValue) {
  meshio::SplitMix64 rng{11};
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    const double x = sample(rng, i);
    worst =
        std::max(worst, ulps(std::exp(static_cast<long double>(x)), shapefit::exp_nonpositive(x)));
  }
  EXPECT_LE(worst, 0.52);
  EXPECT_GT(worst, 0.4);  // the reference resolves the rounding: a result off by nothing is suspect
}

TEST(ExpNonpositive, IsOneAtZeroAndOnePlusXForTinyX) {
  EXPECT_EQ(shapefit::exp_nonpositive(0.0), 1.0);
  EXPECT_EQ(shapefit::exp_nonpositive(-0.0), 1.0);
  EXPECT_EQ(shapefit::exp_nonpositive(-1e-300), 1.0);
  // Doubles below 1 are 2^-53 apart: e^(-2^-53) rounds to 1 - 2^-53, e^(-2^-55) to 1.
  EXPECT_EQ(shapefit::exp_nonpositive(-std::ldexp(1.0, -53)), 1.0 - std::ldexp(1.0, -53));
  EXPECT_EQ(shapefit::exp_nonpositive(-std::ldexp(1.0, -55)), 1.0);
}

TEST(ExpNonpositive, IsMonotoneAcrossTheTablesSteps) {
  // Either side of x = -(j + 1/2) ln2 / 128, where the reduction's k changes, e^x must not jump.
  for (int j = 0; j < 128 * 30; j += 7) {
    const double x = -(j + 0.5) * std::log(2.0) / 128;
    const double lo = std::nextafter(x, -INFINITY), hi = std::nextafter(x, INFINITY);
    EXPECT_LE(shapefit::exp_nonpositive(lo), shapefit::exp_nonpositive(hi)) << j;
    EXPECT_LE(shapefit::exp_nonpositive(lo), shapefit::exp_nonpositive(x)) << j;
    EXPECT_LE(shapefit::exp_nonpositive(x), shapefit::exp_nonpositive(hi)) << j;
  }
}

// Entry pair i is 2^(i/128) = H_i (1 + T_i): H_i the nearest double, T_i the rest, to long
// double's 64 bits (exp2l is within about an ulp of those).
TEST(ExpNonpositive, TheTableHoldsTwoToTheIOver128AsANearestDoubleAndItsRest) {
  for (int i = 0; i < 128; ++i) {
    const long double v = std::exp2(static_cast<long double>(i) / 128);
    const double H =
        __builtin_bit_cast(double, shapefit::kExpTable[2 * i + 1] + (uint64_t(i) << 45));
    const double T = __builtin_bit_cast(double, shapefit::kExpTable[2 * i]);
    EXPECT_LE(ulps(v, H), 0.5 + 1e-3) << i;
    EXPECT_LE(std::abs(H * (1.0L + T) - v) / v, 0x1p-62L) << i;
  }
}
