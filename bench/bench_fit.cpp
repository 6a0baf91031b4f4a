// The table behind Coetzee & Nel (2014) Fig. 5: clump volume error against N per shape class, on
// every real scan in ../shared/scans, with the time per fit on one core; and the comparison with
// the distance-transform start alone and with the CLUMP code's published figures.
// Usage: bench_fit [N...]   (default 10 35 75)
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "meshio/decimate_mesh.h"
#include "meshio/load_mesh.h"
#include "meshio/mass_properties.h"
#include "shapefit/fit_clump.h"
#include "shapefit/shape_descriptors.h"

namespace fs = std::filesystem;

namespace {

meshio::Unit unit_of(const fs::path& p) {
  const std::string n = p.filename().string();
  if (p.parent_path().filename() == "augmented-stacking-quarry-stones")
    return (n == "low_res_E34.ply" || n == "remeshed_high_res_A0.ply") ? meshio::Unit::mm
                                                                       : meshio::Unit::m;
  const int id = std::stoi(n.substr(6, 3));
  return (id >= 174 && id <= 178) ? meshio::Unit::m : meshio::Unit::cm;
}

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
  for (int i = 1; i < argc; ++i) Ns.push_back(std::stoi(argv[i]));
  if (Ns.empty()) Ns = {10, 35, 75};
  const fs::path root = fs::path(ROCKCLUMP_SHARED_DIR) / "scans";
  std::vector<fs::path> files;
  for (const auto& set : fs::directory_iterator(root))
    for (const auto& f : fs::directory_iterator(set.path()))
      if (f.path().extension() == ".ply" || f.path().extension() == ".obj")
        files.push_back(f.path());
  std::sort(files.begin(), files.end());

  if (speed_only) files.clear();
  std::vector<Row> rows;
  std::map<std::string, int> class_count;
  for (const auto& f : files) {
    const meshio::Mesh mesh = meshio::load_mesh(f.string(), unit_of(f));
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
    meshio::Mesh sphere6;  // icosphere, 5 subdivisions
    {
      const double t = (1.0 + std::sqrt(5.0)) / 2.0;
      std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                        {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                        {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
      std::vector<Eigen::Vector3i> f = {
          {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
          {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
          {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
      for (auto& p : v) p.normalize();
      for (int l = 0; l < 5; ++l) {
        std::map<std::pair<int, int>, int> mid;
        auto midpoint = [&](int a, int b) {
          auto key = std::minmax(a, b);
          auto it = mid.find(key);
          if (it != mid.end()) return it->second;
          v.push_back((v[a] + v[b]).normalized());
          return mid[key] = static_cast<int>(v.size()) - 1;
        };
        std::vector<Eigen::Vector3i> g;
        for (const auto& tri : f) {
          const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                    c = midpoint(tri[2], tri[0]);
          g.push_back({tri[0], a, c});
          g.push_back({tri[1], b, a});
          g.push_back({tri[2], c, b});
          g.push_back({a, b, c});
        }
        f = g;
      }
      sphere6.V.resize(static_cast<int>(v.size()), 3);
      for (size_t i = 0; i < v.size(); ++i) sphere6.V.row(i) = v[i];
      sphere6.F.resize(static_cast<int>(f.size()), 3);
      for (size_t i = 0; i < f.size(); ++i) sphere6.F.row(i) = f[i];
    }
    auto scaled = [](meshio::Mesh m, Eigen::Vector3d a) {
      for (int i = 0; i < m.V.rows(); ++i) m.V.row(i) = m.V.row(i).cwiseProduct(a.transpose());
      return m;
    };
    // Octahedron and cube, their faces split so the fit sees the faces (as scans do).
    auto subdivided = [](meshio::Mesh m, int levels) {
      for (int l = 0; l < levels; ++l) {
        std::map<std::pair<int, int>, int> mid;
        std::vector<Eigen::Vector3d> v;
        for (int i = 0; i < m.V.rows(); ++i) v.push_back(m.V.row(i).transpose());
        auto midpoint = [&](int a, int b) {
          auto key = std::minmax(a, b);
          auto it = mid.find(key);
          if (it != mid.end()) return it->second;
          v.push_back(0.5 * (v[a] + v[b]));
          return mid[key] = static_cast<int>(v.size()) - 1;
        };
        meshio::Mesh o;
        o.F.resize(4 * m.F.rows(), 3);
        for (int f = 0; f < m.F.rows(); ++f) {
          const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
          const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
          o.F.row(4 * f) << a, ab, ca;
          o.F.row(4 * f + 1) << b, bc, ab;
          o.F.row(4 * f + 2) << c, ca, bc;
          o.F.row(4 * f + 3) << ab, bc, ca;
        }
        o.V.resize(static_cast<int>(v.size()), 3);
        for (size_t i = 0; i < v.size(); ++i) o.V.row(i) = v[i].transpose();
        m = o;
      }
      return m;
    };
    meshio::Mesh octa, cube;
    octa.V.resize(6, 3);
    octa.V << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
    octa.F.resize(8, 3);
    octa.F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
    cube.V.resize(8, 3);
    for (int i = 0; i < 8; ++i)
      cube.V.row(i) << (i & 1 ? 1 : -1), (i & 2 ? 1 : -1), (i & 4 ? 1 : -1);
    cube.F.resize(12, 3);
    cube.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4,
        6, 1, 3, 5, 3, 7, 5;
    const std::vector<std::pair<std::string, meshio::Mesh>> shapes = {
        {"ellipsoid 1:0.75:0.5", scaled(sphere6, Eigen::Vector3d(0.02, 0.015, 0.01))},
        {"octahedron", scaled(subdivided(octa, 5), Eigen::Vector3d::Constant(0.02))},
        {"cube", scaled(subdivided(cube, 5), Eigen::Vector3d::Constant(0.01))}};
    std::printf(
        "\nSimple shapes (CLUMP distance transform: net -12..-22 %% at N=10, -7..-15 %% at 35, "
        "-1..-6 %% at 75)\n");
    std::printf("%-22s %4s %10s %10s %10s %12s %8s\n", "shape", "N", "net %", "missing %",
                "excess %", "miss+exc %", "s/fit");
    for (const auto& [name, mesh] : shapes)
      for (int n : Ns) {
        shapefit::FitOptions o;
        o.spheres = n;
        const auto r = shapefit::fit_clump(mesh, o);
        const auto& m = r.clump.metrics;
        std::printf("%-22s %4d %+10.2f %10.2f %10.2f %12.2f %8.2f\n", name.c_str(), n,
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
  for (int n : {10, 75}) {
    shapefit::FitOptions o;
    o.spheres = n;
    const auto r = shapefit::fit_clump(m5k, o);
    std::printf(
        "  N = %-3d %.2f s (goal %.1f s): start %.2f, optimise %.2f (%d evaluations), volumes "
        "%.2f, mass %.2f\n",
        n, r.seconds, n == 10 ? 0.2 : 2.0, r.seconds_start, r.seconds_optimise, r.evaluations,
        r.seconds_metrics, r.seconds_mass);
  }
  return 0;
}
