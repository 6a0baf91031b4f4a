// rockclump library build PATH... -n 10,35,75 [--unit U] [--density RHO] [-j J] -o LIB.json
// rockclump library show LIB.json [--json]
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "clumplib/atomic_write.h"
#include "clumplib/export_library.h"
#include "clumplib/library_io.h"
#include "commands.h"
#include "json_params.h"
#include "library_builder.h"
#include "meshio/check_mesh.h"
#include "meshio/load_mesh.h"
#include "meshio/mesh_error.h"
#include "shapefit/make_template.h"

namespace rockclump_cli {
namespace {

namespace fs = std::filesystem;

int export_library_command(const std::string& file, const std::string& target, int n,
                           const std::string& mass_model, int pour, const std::string& out) {
  clumplib::ExportOptions opt;
  clumplib::ExportTarget to;
  try {
    to = clumplib::parse_export_target(target);
  } catch (const std::invalid_argument& e) {
    return print_error("--to", e.what(), ""), kExitBadInput;
  }
  try {
    opt.mass_model = clumplib::parse_mass_model(mass_model);
  } catch (const std::invalid_argument& e) {
    return print_error("--mass-model", e.what(), ""), kExitBadInput;
  }
  if (n < 1)
    return print_error("-n", "must be at least 1", "one of the library's N"), kExitBadInput;
  if (pour < 1 || pour > clumplib::kMaxExamplePour)
    return print_error("--pour", "must be 1 to " + std::to_string(clumplib::kMaxExamplePour),
                       "the example pour is a start; a larger one is the engine's own input"),
           kExitBadInput;
  opt.spheres = n;
  opt.pour_count = pour;
  clumplib::Library L;
  if (!read_library_or_report(file, L)) return kExitBadInput;
  if (to == clumplib::ExportTarget::vtk) attach_meshes(L, opt);
  std::vector<clumplib::ExportedFile> files;
  try {
    files = clumplib::export_library(L, to, opt);
  } catch (const clumplib::ExportError& e) {
    return print_error(file, e.what(), "see rockclump library show"), kExitBadInput;
  }
  try {
    clumplib::write_export(out, files);
  } catch (const clumplib::WriteError& e) {
    print_located_error(e.what(), e.hint());
    return kExitBadInput;
  }
  std::printf("%zu files for %s (%zu templates, %d spheres, mass model %s) -> %s\n", files.size(),
              target.c_str(), L.templates.size(), n, mass_model.c_str(), out.c_str());
  return kExitOk;
}

}  // namespace

Runner add_library(CLI::App& app) {
  struct Args {
    std::vector<std::string> paths;
    std::string spheres = "10,35,75", unit = "mm", out, show_file;
    double density = 2610;
    int jobs = 0;
    bool json = false;
    std::string export_file, target, mass_model = "mesh";
    int export_n = 10, pour = 100;
  };
  auto a = std::make_shared<Args>();
  CLI::App* lib = app.add_subcommand("library", "Build, show and export clump libraries");
  lib->require_subcommand(1);
  CLI::App* build = lib->add_subcommand("build", "Fit every scan in folders/files into a library");
  build->add_option("paths", a->paths, "scan files or folders")->required();
  build->add_option("-n,--spheres", a->spheres,
                    "spheres per clump, comma separated (default 10,35,75)");
  build->add_option("--unit", a->unit, "unit of the scans: um, mm, cm, m or in (default mm)");
  build->add_option("--density", a->density, "particle density, kg/m3 (default 2610)");
  build->add_option("-j,--jobs", a->jobs, "parallel fits (default: all cores)")
      ->check(CLI::Range(0, 4096));
  build->add_option("-o,--out", a->out, "library file to write")->required();
  CLI::App* show =
      lib->add_subcommand("show", "Print a library's Table 1 and volume error against N");
  show->add_option("library", a->show_file, "library file")->required();
  show->add_flag("--json", a->json, "as JSON");
  CLI::App* exp = lib->add_subcommand(
      "export", "Write the library's N-sphere clumps for LIGGGHTS, LAMMPS, Yade, PFC3D or VTK");
  exp->add_option("library", a->export_file, "library file")->required();
  exp->add_option("--to", a->target, "liggghts, lammps, yade, pfc3d or vtk")->required();
  exp->add_option("-n,--spheres", a->export_n, "spheres per clump: one N of the library");
  exp->add_option("--mass-model", a->mass_model, "uncorrected, union or mesh (default mesh)");
  exp->add_option("--pour", a->pour, "clumps in the example pour (default 100)");
  exp->add_option("-o,--out", a->out, "folder to write")->required();
  return [a, build, show, exp]() -> int {
    if (exp->parsed())
      return export_library_command(a->export_file, a->target, a->export_n, a->mass_model, a->pour,
                                    a->out);
    if (show->parsed()) {
      clumplib::Library L;
      if (!read_library_or_report(a->show_file, L)) return kExitBadInput;
      // Volume error against N per class: medians.
      std::map<std::string, std::map<int, std::vector<double>>> err;
      for (const auto& t : L.templates)
        for (const auto& c : t.clumps)
          err[t.shape_class][c.spheres].push_back(c.clump.metrics.volume_error_pct);
      auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
      };
      if (a->json) {
        nlohmann::json j;
        for (const auto& [c, s] : L.classes) {
          j["classes"][c] = {{"percent", 100 * s.fraction},
                             {"count", s.count},
                             {"rmin_mm", s.rmin_m * 1e3},
                             {"rmax_mm", s.rmax_m * 1e3},
                             {"rave_mm", s.rave_m * 1e3}};
          for (const auto& [n, v] : err[c])
            j["volume_error_pct_median"][c][std::to_string(n)] = median(v);
        }
        j["templates"] = L.templates.size();
        j["particle_density_kg_m3"] = L.particle_density_kg_m3;
        std::cout << j.dump() << "\n";
        return kExitOk;
      }
      std::printf("%zu templates, particle density %g kg/m3\n\n", L.templates.size(),
                  L.particle_density_kg_m3);
      std::printf("%-13s %6s %10s %10s %10s\n", "class", "%", "Rmin mm", "Rmax mm", "Rave mm");
      for (const auto& [c, s] : L.classes)
        std::printf("%-13s %6.0f %10.1f %10.1f %10.1f\n", c.c_str(), 100 * s.fraction,
                    s.rmin_m * 1e3, s.rmax_m * 1e3, s.rave_m * 1e3);
      std::printf("\nmedian volume error (%%) against spheres per clump\n%-13s", "class");
      for (int n : L.fit.spheres) std::printf(" %8d", n);
      std::printf("\n");
      for (const auto& [c, byn] : err) {
        std::printf("%-13s", c.c_str());
        for (int n : L.fit.spheres) std::printf(" %+8.2f", byn.count(n) ? median(byn.at(n)) : NAN);
        std::printf("\n");
      }
      return kExitOk;
    }
    (void)build;
    std::vector<int> Ns;
    try {
      std::stringstream ss(a->spheres);
      std::string tok;
      while (std::getline(ss, tok, ',')) {
        size_t used = 0;
        const int n = std::stoi(tok, &used);
        if (used != tok.size() || n < 1 || n > shapefit::kMaxSpheres)
          throw std::invalid_argument(tok);
        Ns.push_back(n);
      }
    } catch (const std::exception&) {
      print_error("-n", "'" + a->spheres + "' is not a list of sphere counts from 1 to 1000",
                  "e.g. -n 10,35,75");
      return kExitBadInput;
    }
    std::sort(Ns.begin(), Ns.end());
    Ns.erase(std::unique(Ns.begin(), Ns.end()), Ns.end());
    if (Ns.empty())
      return print_error("-n", "no sphere counts given", "e.g. -n 10,35,75"), kExitBadInput;
    // (A library written at 50 kg/m3 was refused by its own reader.)
    if (!particle_density_ok(a->density)) return kExitBadInput;
    meshio::Unit unit;
    try {
      unit = meshio::parse_unit(a->unit);
    } catch (const meshio::MeshError& e) {
      return print_error("--unit", e.what(), e.hint()), kExitBadInput;
    }
    const std::vector<std::string> files = expand_scan_paths(a->paths);
    if (files.empty())
      return print_error(a->paths[0], "no scan files found", ".stl, .ply, .obj or .off"),
             kExitBadInput;
    if (!output_file_ready(a->out)) return kExitBadInput;
    std::unique_ptr<tbb::global_control> limit;
    if (a->jobs > 0)
      limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    a->jobs);

    std::vector<std::string> errors;
    clumplib::Library L = build_library(files, unit, Ns, a->density, errors);
    int failed = 0;
    for (size_t i = 0; i < files.size(); ++i)
      if (!errors[i].empty()) {
        std::cerr << "error: " << files[i] << ": " << errors[i] << "\n";
        ++failed;
      }
    L.classes = clumplib::class_statistics(L.templates);
    if (L.templates.empty()) {
      print_error(a->out, "not written: no scan could be fitted", "see the errors above");
      return kExitBadInput;
    }
    try {
      clumplib::write_library(a->out, L);
    } catch (const clumplib::WriteError& e) {
      print_located_error(e.what(), e.hint());
      return kExitBadInput;
    } catch (const clumplib::LibraryError& e) {
      std::cerr << "error: " << e.what() << " (the previous library, if any, is intact)\n";
      return kExitBadInput;
    }
    std::printf("%zu templates (%d failed) -> %s\n", L.templates.size(), failed, a->out.c_str());
    return failed ? kExitPartial : kExitOk;
  };
}

}  // namespace rockclump_cli
