// rockclump run [SCANS_DIR] [-o OUT] [--unit U] [--quick] [-j J]: scans to a report.
// Stages (each skipped when its output is up to date with its inputs):
//   1 inspect  OUT/inspect.json        every scan checked and measured; bad scans reported
//   2 library  OUT/library.json        10, 35 and 75-sphere clumps of every good scan
//   3 exports  OUT/exports/<engine>_n<N>/ LIGGGHTS, LAMMPS, Yade, PFC3D (N = 10), VTK (every N)
//   4 report   OUT/report.html (+ csv, png)
// Later stages of the product (experiments, calibration, diagnosis) are listed in the report as
// not yet built.
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "clumplib/atomic_write.h"
#include "clumplib/library_io.h"
#include "commands.h"
#include "json_params.h"
#include "library_builder.h"
#include "meshio/check_mesh.h"
#include "meshio/load_mesh.h"
#include "meshio/mass_properties.h"
#include "meshio/mesh_error.h"
#include "report.h"
#include "shapefit/shape_descriptors.h"

namespace rockclump_cli {
namespace {

namespace fs = std::filesystem;

std::string hex(uint64_t v) {
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

// A stage is up to date when its outputs exist and its stamp holds the same input fingerprint.
struct Stamps {
  fs::path dir;
  bool fresh(const std::string& stage, const std::string& key,
             const std::vector<fs::path>& outputs) const {
    for (const auto& o : outputs)
      if (!fs::exists(o)) return false;
    std::ifstream in(dir / stage);
    std::string have;
    std::getline(in, have);
    return have == key;
  }
  void mark(const std::string& stage, const std::string& key) const {
    clumplib::atomic_write((dir / stage).string(), key + "\n");
  }
};

uint64_t fnv(const std::string& s, uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

Runner add_run(CLI::App& app) {
  struct Args {
    std::string scans = ROCKCLUMP_DEFAULT_SCANS, out = "rockclump-out", unit = "mm";
    bool quick = false;
    int jobs = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("run", "The main job: scans to clump library and report");
  sub->add_option("scans", a->scans, "folder of scans (default: the embedded default rocks)");
  sub->add_option("-o,--out", a->out, "output folder (default rockclump-out)");
  sub->add_option("--unit", a->unit, "unit of the scans: mm, cm or m (default mm)");
  sub->add_flag("--quick", a->quick, "reduced sizes for a quick look");
  sub->add_option("-j,--jobs", a->jobs, "parallel jobs (default: all cores)");
  return [a]() -> int {
    const auto t0 = std::chrono::steady_clock::now();
    std::unique_ptr<tbb::global_control> limit;
    if (a->jobs > 0)
      limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    a->jobs);
    meshio::Unit unit;
    try {
      unit = meshio::parse_unit(a->unit);
    } catch (const meshio::MeshError& e) {
      return print_error("--unit", e.what(), e.hint()), kExitBadInput;
    }
    const std::vector<std::string> files = expand_scan_paths({a->scans});
    if (files.empty())
      return print_error(a->scans, "no scan files found", ".stl, .ply, .obj or .off"),
             kExitBadInput;
    const fs::path out = a->out;
    std::error_code ec;
    fs::create_directories(out / ".stamps", ec);
    if (ec)
      return print_error(a->out, "cannot create the output folder: " + ec.message(),
                         "check permissions"),
             kExitBadInput;
    const Stamps stamps{out / ".stamps"};
    std::string inputs = a->unit;
    for (const auto& f : files) inputs += "\n" + f + " " + hex(file_fingerprint(f));
    const std::vector<int> Ns = {10, 35, 75};
    const int stages = 4;
    auto stage_line = [&](int k, const char* name, const char* what) {
      std::fprintf(stderr, "[%d/%d] %-8s %s\n", k, stages, name, what);
    };
    int bad_scans = 0;

    // 1. inspect
    const fs::path inspect_json = out / "inspect.json";
    const std::string k1 = hex(fnv(inputs));
    if (stamps.fresh("inspect", k1, {inspect_json})) {
      stage_line(1, "inspect", "up to date");
      for (const auto& r : nlohmann::json::parse(std::ifstream(inspect_json)))
        if (r.contains("error")) ++bad_scans;
    } else {
      stage_line(1, "inspect", "checking and measuring the scans");
      nlohmann::json rows = nlohmann::json::array();
      for (const auto& f : files) {
        nlohmann::json r = {{"file", f}};
        try {
          const meshio::Mesh m = meshio::load_mesh(f, unit);
          meshio::require_solid(meshio::check_mesh(m));
          const auto mp = meshio::mass_properties(m);
          const auto d = shapefit::shape_descriptors(m, mp);
          r["volume_m3"] = mp.volume_m3;
          r["equivalent_diameter_m"] = mp.equivalent_diameter_m;
          r["principal_dims_m"] = {mp.principal_dims_m[0], mp.principal_dims_m[1],
                                   mp.principal_dims_m[2]};
          r["shape_class"] = shapefit::shape_class_name(d.shape_class);
          r["elongation"] = d.elongation;
          r["flatness"] = d.flatness;
          r["sphericity"] = d.sphericity;
        } catch (const meshio::MeshError& e) {
          r["error"] = std::string(e.what()) + " (" + e.hint() + ")";
          print_error(f, e.what(), e.hint());
          ++bad_scans;
        }
        rows.push_back(r);
      }
      clumplib::atomic_write(inspect_json.string(), rows.dump(1) + "\n");
      stamps.mark("inspect", k1);
    }

    // 2. library
    const fs::path lib_json = out / "library.json";
    const std::string k2 = hex(fnv(inputs + "\nN 10,35,75 rho 2610"));
    if (stamps.fresh("library", k2, {lib_json})) {
      stage_line(2, "library", "up to date");
    } else {
      stage_line(2, "library", "fitting 10, 35 and 75-sphere clumps");
      std::vector<std::string> errors;
      const clumplib::Library L = build_library(files, unit, Ns, 2610, errors);
      if (L.templates.empty())
        return print_error(a->scans, "no scan could be fitted", "see the errors above"),
               kExitBadInput;
      clumplib::write_library(lib_json.string(), L);
      stamps.mark("library", k2);
    }

    // 3. exports
    const fs::path exports = out / "exports";
    const std::string k3 = hex(fnv(k2 + hex(file_fingerprint(lib_json.string())) + " exports 1"));
    int failed_exports = 0;
    if (stamps.fresh("exports", k3, {exports})) {
      stage_line(3, "exports", "up to date");
    } else {
      stage_line(3, "exports", "LIGGGHTS, LAMMPS, Yade, PFC3D and VTK files");
      failed_exports = static_cast<int>(
          write_exports(clumplib::read_library(lib_json.string()), exports.string()).size());
      if (!failed_exports) stamps.mark("exports", k3);
    }

    // 4. report
    const fs::path report = out / "report.html";
    const std::string k4 = hex(fnv(k3 + hex(file_fingerprint(lib_json.string())) +
                                   hex(file_fingerprint(inspect_json.string()))));
    if (stamps.fresh("report", k4, {report})) {
      stage_line(4, "report", "up to date");
    } else {
      stage_line(4, "report", "writing tables, plots and the report");
      write_report(out, clumplib::read_library(lib_json.string()),
                   nlohmann::json::parse(std::ifstream(inspect_json)));
      stamps.mark("report", k4);
    }
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s written in %.0f s (%zu scans, %d could not be used)\n", report.string().c_str(),
                sec, files.size(), bad_scans);
    return bad_scans || failed_exports ? kExitPartial : kExitOk;
  };
}

}  // namespace rockclump_cli
