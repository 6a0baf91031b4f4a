#include "shapefit/default_rock_set.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "meshio/make_rock.h"
#include "meshio/mass_properties.h"
#include "shapefit/shape_descriptors.h"

namespace shapefit {
namespace {

struct ClassRecipe {
  ShapeClass cls;
  double fraction;                    // of the sample (Table 1, % / 100)
  double rmin_m, rmax_m, rave_m;      // equivalent radius (Table 1)
  double el_lo, el_hi, fl_lo, fl_hi;  // axis-ratio ranges inside the Zingg region, margin 0.05
};

// Coetzee & Nel (2014), Table 1.
constexpr std::array<ClassRecipe, 4> kTable1{{
    {ShapeClass::equant, 0.16, 10.4e-3, 17.0e-3, 13.2e-3, 0.72, 0.95, 0.72, 0.95},
    {ShapeClass::long_, 0.20, 13.9e-3, 21.2e-3, 15.6e-3, 0.42, 0.60, 0.72, 0.95},
    {ShapeClass::flat, 0.24, 9.8e-3, 19.3e-3, 16.3e-3, 0.72, 0.95, 0.38, 0.60},
    {ShapeClass::intermediate, 0.40, 10.4e-3, 21.3e-3, 16.1e-3, 0.45, 0.60, 0.45, 0.60},
}};

// Radii Rmin + (Rmax - Rmin) u^p over stratified u in [0, 1], p such that the mean is Rave.
std::vector<double> class_radii(const ClassRecipe& c, int n) {
  std::vector<double> u(n);
  for (int i = 0; i < n; ++i) u[i] = n == 1 ? 0.5 : static_cast<double>(i) / (n - 1);
  auto mean = [&](double p) {
    double s = 0;
    for (double x : u) s += c.rmin_m + (c.rmax_m - c.rmin_m) * std::pow(x, p);
    return s / n;
  };
  double lo = 0.05, hi = 20;  // mean falls as p rises
  for (int it = 0; it < 200; ++it) {
    const double mid = std::sqrt(lo * hi);
    (mean(mid) > c.rave_m ? lo : hi) = mid;
  }
  std::vector<double> r(n);
  for (int i = 0; i < n; ++i) r[i] = c.rmin_m + (c.rmax_m - c.rmin_m) * std::pow(u[i], lo);
  return r;
}

// Largest-remainder rounding of the class fractions to whole particles.
std::array<int, 4> class_counts(int count) {
  std::array<int, 4> n{};
  std::array<double, 4> rem{};
  int total = 0;
  for (int k = 0; k < 4; ++k) {
    const double want = kTable1[k].fraction * count;
    n[k] = static_cast<int>(std::floor(want));
    rem[k] = want - n[k];
    total += n[k];
  }
  while (total < count) {
    const int k = static_cast<int>(std::max_element(rem.begin(), rem.end()) - rem.begin());
    ++n[k];
    rem[k] = -1;
    ++total;
  }
  return n;
}

double lerp(double a, double b, double t) { return a + (b - a) * t; }

}  // namespace

std::vector<GeneratedRock> default_rock_set(uint64_t seed, int count) {
  std::vector<GeneratedRock> out;
  const std::array<int, 4> counts = class_counts(count);
  int index = 0;
  for (int k = 0; k < 4; ++k) {
    const ClassRecipe& c = kTable1[k];
    const std::vector<double> radii = class_radii(c, counts[k]);
    for (int i = 0; i < counts[k]; ++i, ++index) {
      // Stratified (golden-ratio) ratios so each class spans its region.
      const double t1 = std::fmod(0.5 + i * 0.6180339887498949, 1.0);
      const double t2 = std::fmod(0.5 + i * 0.7548776662466927, 1.0);
      for (uint64_t attempt = 0;; ++attempt) {
        meshio::RockShape shape;
        shape.elongation = lerp(c.el_lo, c.el_hi, t1);
        shape.flatness = lerp(c.fl_lo, c.fl_hi, t2);
        shape.equivalent_diameter_m = 2.0 * radii[i];
        meshio::Mesh m = meshio::make_rock(shape, seed * 1000003ull + index * 7919ull + attempt);
        const meshio::MassProperties mp = meshio::mass_properties(m);
        const ShapeDescriptors d = shape_descriptors(m, mp);
        if (d.shape_class == c.cls || attempt >= 50) {
          char name[64];
          std::snprintf(name, sizeof name, "rock_%02d_%s", index + 1,
                        shape_class_name(c.cls).c_str());
          out.push_back({name, c.cls, std::move(m)});
          break;
        }
      }
    }
  }
  return out;
}

}  // namespace shapefit
