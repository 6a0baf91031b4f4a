// e^x for x in [-700, 0], branch-free and inline, so that a loop of them vectorises (a call to
// libm's exp does not, and was a third of a fit's time).
#pragma once
#include <cstdint>

namespace shapefit {

// Input: x (dimensionless), -700 <= x <= 0. Output: e^x, within 2 ulp of std::exp's (checked in
// tests/shapefit/test_exp_nonpositive.cpp).
// Cody and Waite's reduction x = n ln 2 + r with |r| <= ln 2 / 2 (ln 2 split into a head with 21
// trailing zero bits, so n ln2_hi is exact, and a tail), the Taylor series of e^r to r^13 (the
// first term left out is below 5e-18 of e^r), and 2^n put into the exponent bits. n is rounded by
// adding 1.5 * 2^52, which leaves it, two's complement, in the low bits of the sum.
inline double exp_nonpositive(double x) {
  constexpr double log2e = 1.4426950408889634074;
  constexpr double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  constexpr double shifter = 6755399441055744.0;  // 1.5 * 2^52
  const double t = x * log2e + shifter;
  const double n = t - shifter;
  const double r = (x - n * ln2_hi) - n * ln2_lo;
  // Estrin's scheme: the terms in pairs, pairs of pairs, ..., a chain 8 operations deep where
  // Horner's rule is 28 (the loops using this are short, so latency is what costs).
  const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const double a1 = 0.5 + r * (1.0 / 6.0), a2 = 1.0 / 24.0 + r * (1.0 / 120.0),
               a3 = 1.0 / 720.0 + r * (1.0 / 5040.0), a4 = 1.0 / 40320.0 + r * (1.0 / 362880.0),
               a5 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0),
               a6 = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);  // 1/12! + r/13!
  const double b1 = a2 + r2 * a3, b2 = a4 + r2 * a5;
  // e^r - 1 first and the 1 added last, so r's low bits are not rounded away early.
  const double p = 1.0 + (((r + r2 * a1) + r4 * b1) + r8 * (b2 + r4 * a6));
  const int64_t k = __builtin_bit_cast(int64_t, t) - INT64_C(0x4338000000000000);  // n
  return p * __builtin_bit_cast(double, (k + 1023) << 52);  // times 2^n, built in the exponent
}

}  // namespace shapefit
