// Clumps of 10, 35 and 75 spheres on every real scan in ../shared/scans: the median volume error,
// missing + excess volume and RMS surface distance (relative to d_eq) all fall as N rises, as
// the study's Fig. 5 shows for volume error; the optimised clumps beat the distance-transform
// start alone. The class fractions are printed (the Table 1 form).
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <map>

#include "meshio/load_mesh.h"
#include "meshio/mass_properties.h"
#include "shapefit/fit_clump.h"
#include "shapefit/shape_descriptors.h"
#include "support/real_scans.h"

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}
}  // namespace

TEST(RealScanFits, MedianErrorsFallAsSpheresPerClumpRiseFrom10To35To75) {
  const auto scans = testshapes::real_scans();
  const std::vector<int> Ns = {10, 35, 75};
  struct Result {
    std::string cls;
    std::array<double, 3> abs_err, miss_exc, rms_rel, dt_miss_exc;
  };
  std::vector<Result> res(scans.size());
  tbb::parallel_for(size_t(0), scans.size(), [&](size_t s) {
    const meshio::Mesh mesh = meshio::load_mesh(scans[s].path, scans[s].unit);
    const auto mp = meshio::mass_properties(mesh);
    res[s].cls = shapefit::shape_class_name(shapefit::shape_descriptors(mesh, mp).shape_class);
    for (int k = 0; k < 3; ++k) {
      shapefit::FitOptions o;
      o.spheres = Ns[k];
      const auto m = shapefit::fit_clump(mesh, o).clump.metrics;
      res[s].abs_err[k] = std::abs(m.volume_error_pct);
      res[s].miss_exc[k] = m.missing_volume_pct + m.excess_volume_pct;
      res[s].rms_rel[k] = m.rms_surface_distance_m / mp.equivalent_diameter_m;
      o.init.method = shapefit::InitMethod::distance;
      o.optimise_spheres = false;
      const auto d = shapefit::fit_clump(mesh, o).clump.metrics;
      res[s].dt_miss_exc[k] = d.missing_volume_pct + d.excess_volume_pct;
    }
  });
  std::map<std::string, int> classes;
  for (const auto& r : res) ++classes[r.cls];
  std::printf("class fractions of %zu real scans:", res.size());
  for (const auto& [c, n] : classes) std::printf(" %s %.0f %%", c.c_str(), 100.0 * n / res.size());
  std::printf("\n");
  std::array<double, 3> err, me, rms, dt;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> a, b, c, d;
    for (const auto& r : res) {
      a.push_back(r.abs_err[k]);
      b.push_back(r.miss_exc[k]);
      c.push_back(r.rms_rel[k]);
      d.push_back(r.dt_miss_exc[k]);
    }
    err[k] = median(a);
    me[k] = median(b);
    rms[k] = median(c);
    dt[k] = median(d);
    std::printf(
        "N=%d median |volume error| %.2f %%, missing+excess %.2f %% (distance start alone %.2f "
        "%%), "
        "RMS/d_eq %.4f\n",
        Ns[k], err[k], me[k], dt[k], rms[k]);
  }
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(err[k + 1], err[k]);
    EXPECT_LT(me[k + 1], me[k]);
    EXPECT_LT(rms[k + 1], rms[k]);
  }
  for (int k = 0; k < 3; ++k) EXPECT_LT(me[k], dt[k]);
  EXPECT_EQ(classes.size(), 4u) << "the real scans span all four classes";
}
