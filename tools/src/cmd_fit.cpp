// rockclump fit FILE [--unit U] (-n N | --tolerance PCT) [--seed S] [--init random|distance]
//                    [--density RHO] [--repair] [--json] [-o CLUMP.json]
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "clumplib/atomic_write.h"
#include "commands.h"
#include "json_params.h"
#include "meshio/check_mesh.h"
#include "meshio/load_mesh.h"
#include "meshio/mass_properties.h"
#include "meshio/mesh_error.h"
#include "meshio/repair_mesh.h"
#include "shapefit/fit_clump.h"
#include "shapefit/shape_descriptors.h"

namespace rockclump_cli {
namespace {

struct FitArgs {
  std::string file, unit = "mm", init = "random", out;
  int n = 0;
  double tolerance = 0, density = 2610;
  uint64_t seed = 1;
  bool json = false, repair = false;
};

}  // namespace

Runner add_fit(CLI::App& app) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* sub = app.add_subcommand("fit", "Fit an N-sphere clump to one scan");
  sub->add_option("file", a->file, "mesh file")->required();
  sub->add_option("--unit", a->unit, "unit of the file: um, mm, cm, m or in (default mm)");
  auto* n = sub->add_option("-n,--spheres", a->n, "number of spheres (1 to 1000)");
  auto* tol = sub->add_option("--tolerance", a->tolerance,
                              "add spheres until missing + excess volume < PCT");
  n->excludes(tol);
  sub->add_option("--seed", a->seed, "seed of the random start (default 1)")->check(seed_range());
  sub->add_option("--init", a->init,
                  "start: random (the study's generator) or distance (distance transform)");
  sub->add_option("--density", a->density, "particle density, kg/m3 (default 2610, the study's)");
  sub->add_flag("--repair", a->repair, "repair the mesh first if it fails a check");
  sub->add_flag("--json", a->json, "print the clump as JSON");
  sub->add_option("-o,--out", a->out, "write the clump JSON here");
  return [a, n, tol]() {
    auto bad = [](const std::string& what, const std::string& msg, const std::string& hint) {
      print_error(what, msg, hint);
      return kExitBadInput;
    };
    if (n->count() == 0 && tol->count() == 0)
      return bad("fit", "give -n N or --tolerance PCT", "e.g. -n 10");
    if (n->count() && (a->n < 1 || a->n > shapefit::kMaxSpheres))
      return bad("-n",
                 "the number of spheres must be between 1 and 1000, not " + std::to_string(a->n),
                 "e.g. -n 10");
    if (tol->count() && !(a->tolerance > 0 && a->tolerance < 100))
      return bad("--tolerance", "must be a percentage between 0 and 100", "e.g. --tolerance 5");
    if (!particle_density_ok(a->density)) return kExitBadInput;
    meshio::Unit unit;
    shapefit::FitOptions o;
    try {
      unit = meshio::parse_unit(a->unit);
      o.init.method = shapefit::parse_init_method(a->init);
    } catch (const meshio::MeshError& e) {
      return bad("--unit", e.what(), e.hint());
    } catch (const std::invalid_argument& e) {
      return bad("--init", e.what(), "use random or distance");
    }
    o.init.seed = a->seed;
    o.density_kg_m3 = a->density;
    o.spheres = n->count() ? a->n : 1;
    meshio::Mesh mesh;
    try {
      mesh = meshio::load_mesh(a->file, unit);
      meshio::MeshChecks c = meshio::check_mesh(mesh);
      if (a->repair) {
        try {
          meshio::require_solid(c);
        } catch (const meshio::MeshError&) {
          std::vector<std::string> changes;
          mesh = meshio::repair_mesh(mesh, changes);
          for (const auto& ch : changes) std::cerr << "repaired: " << a->file << ": " << ch << "\n";
          c = meshio::check_mesh(mesh);
        }
      }
      meshio::require_solid(c);  // an open or broken mesh is refused before fitting
    } catch (const meshio::MeshError& e) {
      return bad(a->file, e.what(), e.hint());
    }
    shapefit::FitReport r;
    bool met = true;
    if (tol->count()) {
      auto t = shapefit::fit_clump_to_tolerance(mesh, a->tolerance, o);
      r = t.fit;
      met = t.met;
    } else {
      r = shapefit::fit_clump(mesh, o);
    }
    const clumplib::Clump& c = r.clump;
    const meshio::MassProperties mp = meshio::mass_properties(mesh);
    nlohmann::json j;
    j["file"] = a->file;
    j["unit"] = meshio::unit_name(unit);
    j["spheres"] = c.spheres.size();
    nlohmann::json scan = nlohmann::json::array(), body = nlohmann::json::array();
    for (const auto& s : shapefit::spheres_in_scan_frame(c))
      scan.push_back({s.centre_m.x(), s.centre_m.y(), s.centre_m.z(), s.radius_m});
    for (const auto& s : c.spheres)
      body.push_back({s.centre_m.x(), s.centre_m.y(), s.centre_m.z(), s.radius_m});
    j["spheres_m"] = scan;
    j["body_spheres_m"] = body;
    j["body_to_scan"] = {{"rotation", json_mat(c.rotation)},
                         {"translation_m", json_vec(c.translation_m)}};
    const auto& m = c.metrics;
    j["volume_error_pct"] = m.volume_error_pct;
    j["missing_volume_pct"] = m.missing_volume_pct;
    j["excess_volume_pct"] = m.excess_volume_pct;
    j["rms_surface_distance_m"] = m.rms_surface_distance_m;
    j["max_surface_distance_m"] = m.max_surface_distance_m;
    j["mesh_volume_m3"] = m.mesh_volume_m3;
    j["union_volume_m3"] = m.union_volume_m3;
    j["sphere_volume_sum_m3"] = m.sphere_volume_sum_m3;
    j["overlap_ratio"] = m.overlap_ratio;
    j["voxel_size_m"] = m.voxel_size_m;
    j["density_kg_m3"] = a->density;
    for (clumplib::MassModelKind k : clumplib::kMassModelKinds) {
      const clumplib::MassModel& mm = c.mass(k);
      // Reported in the scan's coordinates, like spheres_m.
      j["mass_models"][clumplib::mass_model_name(k)] = {
          {"mass_kg", mm.mass_kg},
          {"centre_of_mass_m", json_vec(c.rotation * mm.centre_of_mass_m + c.translation_m)},
          {"inertia_kgm2", json_mat(c.rotation * mm.inertia_kgm2 * c.rotation.transpose())}};
    }
    j["shape_class"] =
        shapefit::shape_class_name(shapefit::shape_descriptors(mesh, mp).shape_class);
    j["objective_start_m2"] = r.objective_start_m2;
    j["objective_end_m2"] = r.objective_end_m2;
    j["init"] = a->init;
    j["seed"] = a->seed;
    if (tol->count()) {
      j["tolerance_pct"] = a->tolerance;
      j["tolerance_met"] = met;
    }
    j["seconds"] = r.seconds;
    if (!a->out.empty()) {
      try {
        clumplib::atomic_write(a->out, j.dump(2) + "\n");
      } catch (const std::exception& e) {
        return bad(a->out, e.what(), "check the folder exists and is writable");
      }
    }
    if (a->json) {
      std::cout << j.dump() << "\n";
    } else {
      std::printf("%s: %zu spheres (%s start, seed %llu), %s\n", a->file.c_str(), c.spheres.size(),
                  a->init.c_str(), static_cast<unsigned long long>(a->seed),
                  j["shape_class"].get<std::string>().c_str());
      std::printf("  volume error %+.2f %%  (missing %.2f %%, excess %.2f %%)\n",
                  m.volume_error_pct, m.missing_volume_pct, m.excess_volume_pct);
      std::printf("  surface distance RMS %.3g mm, max %.3g mm; overlap ratio %.2f; %.2f s\n",
                  m.rms_surface_distance_m * 1e3, m.max_surface_distance_m * 1e3, m.overlap_ratio,
                  r.seconds);
      for (clumplib::MassModelKind k : clumplib::kMassModelKinds)
        std::printf("  mass (%s): %.4g g\n", clumplib::mass_model_name(k).c_str(),
                    c.mass(k).mass_kg * 1e3);
    }
    if (tol->count() && !met) {
      print_error(a->file, "tolerance not met with 1000 spheres; the best clump found was written",
                  "raise --tolerance");
      return kExitPartial;
    }
    return kExitOk;
  };
}

}  // namespace rockclump_cli
