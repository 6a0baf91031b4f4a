// Command-line numbers for the benchmarks: a bad one gets one error line and exit code 2, never
// an uncaught exception.
#pragma once
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace benchargs {

// Inputs: the argument's text, the range it must lie in, and the usage line for the hint.
// Output: the integer; exits with code 2 when the text is not an integer in [lo, hi].
inline long integer(const char* text, long lo, long hi, const char* usage) {
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(text, &end, 10);
  if (*text == '\0' || *end != '\0' || errno != 0 || n < lo || n > hi) {
    std::fprintf(stderr, "error: %s: not an integer from %ld to %ld (usage: %s)\n", text, lo, hi,
                 usage);
    std::exit(2);
  }
  return n;
}

// The same for a real number in [lo, hi] (finite).
inline double number(const char* text, double lo, double hi, const char* usage) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text, &end);
  if (*text == '\0' || *end != '\0' || errno != 0 || !std::isfinite(x) || x < lo || x > hi) {
    std::fprintf(stderr, "error: %s: not a number from %g to %g (usage: %s)\n", text, lo, hi,
                 usage);
    std::exit(2);
  }
  return x;
}

}  // namespace benchargs
