// The table behind Coetzee & Nel (2014) Fig. 5: clump volume error against N per shape class, on
// every real scan in ../shared/scans, with the time per fit on one core; and the comparison with
// the distance-transform start alone and with the CLUMP code's published figures.
// Usage: bench_fit [--speed] [N...]   (default 10 35 75; --speed: only the 5k-face timing)
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bench_args.h"
#include "meshio/decimate_mesh.h"
#include "meshio/load_mesh.h"
#include "meshio/mass_properties.h"
#include "shapefit/fit_clump.h"
#include "shapefit/shape_descriptors.h"
#include "simple_shapes.h"
#include "support/real_scans.h"

namespace fs = std::filesystem;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct Row {
  std::string cls;
  int n;
  double err, miss_exc, rms_rel, seconds, dt_miss_exc, dt_rms_rel;
};

}  // namespace

int main(int argc, char** argv) {
  const bool speed_only = argc > 1 && std::string(argv[1]) == "--speed";
  if (speed_only) --argc, ++argv;
  tbb::global_control one_core(tbb::global_control::max_allowed_parallelism, 1);
  std::vector<int> Ns;
  for (int i = 1; i < argc; ++i)
    Ns.push_back(
        static_cast<int>(benchargs::integer(argv[i], 1, 1000, "bench_fit [--speed] [N...]")));
  if (Ns.empty()) Ns = {10, 35, 75};
  const fs::path root = fs::path(testshapes::shared_dir()) / "scans";
  std::vector<testshapes::RealScan> files = testshapes::real_scans();
  if (speed_only) files.clear();
  std::vector<Row> rows;
  std::map<std::string, int> class_count;
  for (const auto& scan : files) {
    const fs::path f = scan.path;
    const meshio::Mesh mesh = meshio::load_mesh(scan.path, scan.unit);
    const auto mp = meshio::mass_properties(mesh);
    const std::string cls =
        shapefit::shape_class_name(shapefit::shape_descriptors(mesh, mp).shape_class);
    ++class_count[cls];
    for (int n : Ns) {
      shapefit::FitOptions o;
      o.spheres = n;
      const auto r = shapefit::fit_clump(mesh, o);
      shapefit::FitOptions dt = o;
      dt.init.method = shapefit::InitMethod::distance;
      dt.optimise_spheres = false;
      const auto d = shapefit::fit_clump(mesh, dt);
      const auto& m = r.clump.metrics;
      rows.push_back({cls, n, m.volume_error_pct, m.missing_volume_pct + m.excess_volume_pct,
                      m.rms_surface_distance_m / mp.equivalent_diameter_m, r.seconds,
                      d.clump.metrics.missing_volume_pct + d.clump.metrics.excess_volume_pct,
                      d.clump.metrics.rms_surface_distance_m / mp.equivalent_diameter_m});
      std::fprintf(stderr, "%-48s %-12s N=%-3d err %+6.2f%% miss+exc %5.2f%% rms/d %.4f  %.2f s\n",
                   f.filename().c_str(), cls.c_str(), n, m.volume_error_pct, rows.back().miss_exc,
                   rows.back().rms_rel, r.seconds);
    }
  }
  std::printf("\nClass fractions of the %zu real scans (Zingg 2/3):", files.size());
  for (const auto& [c, k] : class_count)
    std::printf("  %s %.0f %%", c.c_str(), 100.0 * k / files.size());
  std::printf(
      "\n\nMedians per class and N (optimised fit, random start; DT = distance-transform start "
      "alone)\n");
  std::printf("%-13s %4s %10s %14s %10s %9s %14s %10s\n", "class", "N", "vol.err %", "miss+exc %",
              "rms/d_eq", "s/fit", "DT miss+exc %", "DT rms/d");
  for (const std::string cls : {"equant", "long", "flat", "intermediate", "all"})
    for (int n : Ns) {
      std::vector<double> e, me, rr, t, de, dr;
      for (const Row& r : rows)
        if ((cls == "all" || r.cls == cls) && r.n == n) {
          e.push_back(r.err);
          me.push_back(r.miss_exc);
          rr.push_back(r.rms_rel);
          t.push_back(r.seconds);
          de.push_back(r.dt_miss_exc);
          dr.push_back(r.dt_rms_rel);
        }
      if (e.empty()) continue;
      std::printf("%-13s %4d %+10.2f %14.2f %10.4f %9.2f %14.2f %10.4f\n", cls.c_str(), n,
                  median(e), median(me), median(rr), median(t), median(de), median(dr));
    }

  // Simple shapes, as the CLUMP code's paper measured them (Angelidakis, Nadimi & Utili 2021,
  // distance-transform method): net volume error -12 to -22 % at N = 10, -7 to -15 % at 35,
  // -1 to -6 % at 75, with the spheres inside the shape (missing + excess close to |net|).
  {
    const auto shapes = bench::simple_shapes();
    std::printf(
        "\nSimple shapes (CLUMP distance transform: net -12..-22 %% at N=10, -7..-15 %% at 35, "
        "-1..-6 %% at 75)\n");
    std::printf("%-22s %4s %10s %10s %10s %12s %8s\n", "shape", "N", "net %", "missing %",
                "excess %", "miss+exc %", "s/fit");
    for (const auto& shape : shapes)
      for (int n : Ns) {
        shapefit::FitOptions o;
        o.spheres = n;
        const auto r = shapefit::fit_clump(shape.mesh, o);
        const auto& m = r.clump.metrics;
        std::printf("%-22s %4d %+10.2f %10.2f %10.2f %12.2f %8.2f\n", shape.name.c_str(), n,
                    m.volume_error_pct, m.missing_volume_pct, m.excess_volume_pct,
                    m.missing_volume_pct + m.excess_volume_pct, r.seconds);
      }
  }

  // One 5k-face scan, one core: the speed goal (N = 10 under 0.2 s, N = 75 under 2 s).
  const fs::path big =
      root / "augmented-stacking-quarry-stones/073ac15d-8ad2-4758-9c8c-5f8339b97edb_Mesh.ply";
  const meshio::Mesh m5k =
      meshio::decimate_mesh(meshio::load_mesh(big.string(), meshio::Unit::m), 5000);
  std::printf("\nA 5,000-face scan (%s decimated), one core:\n", big.filename().c_str());
  // Five repeats: the fastest is the machine's speed, the median shows how much it wanders
  // (a shared machine's clock does).
  for (int n : {10, 75}) {
    shapefit::FitOptions o;
    o.spheres = n;
    std::vector<shapefit::FitReport> runs;
    for (int rep = 0; rep < 5; ++rep) runs.push_back(shapefit::fit_clump(m5k, o));
    std::sort(runs.begin(), runs.end(),
              [](const auto& a, const auto& b) { return a.seconds < b.seconds; });
    const auto& r = runs.front();
    std::printf(
        "  N = %-3d %.2f s fastest of 5, median %.2f s (goal %.1f s): start %.2f, optimise %.2f "
        "(%d evaluations), volumes %.2f, mass %.2f\n",
        n, r.seconds, runs[2].seconds, n == 10 ? 0.2 : 2.0, r.seconds_start, r.seconds_optimise,
        r.evaluations, r.seconds_metrics, r.seconds_mass);
  }
  return 0;
}
