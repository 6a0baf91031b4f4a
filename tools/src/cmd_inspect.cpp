// rockclump inspect FILE... [--unit U] [--repair] [--decimate F] [--json]
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "json_params.h"
#include "meshio/check_mesh.h"
#include "meshio/decimate_mesh.h"
#include "meshio/load_mesh.h"
#include "meshio/mass_properties.h"
#include "meshio/mesh_error.h"
#include "meshio/oriented_bounding_box.h"
#include "meshio/repair_mesh.h"
#include "shapefit/shape_descriptors.h"

namespace rockclump_cli {
namespace {

struct InspectArgs {
  std::vector<std::string> files;
  std::string unit = "mm";
  bool repair = false;
  bool json = false;
  int decimate = 0;
};

nlohmann::json inspect_one(const std::string& file, const InspectArgs& a, meshio::Unit unit) {
  meshio::Mesh mesh = meshio::load_mesh(file, unit);
  meshio::MeshChecks checks = meshio::check_mesh(mesh);
  std::vector<std::string> changes;
  bool usable = true;
  try {
    meshio::require_solid(checks);
  } catch (const meshio::MeshError&) {
    usable = false;
    if (!a.repair) throw;
  }
  if (!usable) {
    mesh = meshio::repair_mesh(mesh, changes);
    checks = meshio::check_mesh(mesh);
    for (const auto& c : changes) std::cerr << "repaired: " << file << ": " << c << "\n";
    try {
      meshio::require_solid(checks);
    } catch (const meshio::MeshError& e) {  // what repair could not fix is still an error
      throw meshio::MeshError(std::string("after --repair: ") + e.what(),
                              "beyond automatic repair; fix the scan in a mesh editor");
    }
  }
  if (a.decimate > 0 && mesh.F.rows() > a.decimate) {
    mesh = meshio::decimate_mesh(mesh, a.decimate);
    checks = meshio::check_mesh(mesh);
    meshio::require_solid(checks);
  }
  if (checks.self_intersecting())
    std::cerr
        << "warning: " << file << ": surface intersects itself at "
        << checks.self_intersecting_pairs
        << " face pairs (volume counts folds by winding number; fix the scan if they are large)\n";
  const meshio::MassProperties mp = meshio::mass_properties(mesh);
  const meshio::OrientedBox obb = meshio::oriented_bounding_box(mesh);
  const shapefit::ShapeDescriptors d = shapefit::shape_descriptors(mesh, mp);
  nlohmann::json j;
  j["file"] = file;
  j["unit"] = meshio::unit_name(unit);
  j["vertices"] = mesh.V.rows();
  j["faces"] = mesh.F.rows();
  j["closed"] = checks.closed();
  j["manifold"] = checks.manifold();
  j["oriented"] = checks.oriented();
  j["self_intersecting"] = checks.self_intersecting();
  j["components"] = checks.components;
  j["degenerate_faces"] = checks.degenerate_faces;
  j["volume_m3"] = mp.volume_m3;
  j["area_m2"] = mp.area_m2;
  j["centroid_m"] = json_vec(mp.centroid_m);
  j["inertia_per_density_m5"] = json_mat(mp.inertia_per_density_m5);
  j["principal_moments_per_density_m5"] = json_vec(mp.principal_moments_per_density_m5);
  j["principal_axes"] = json_mat(mp.principal_axes);
  j["principal_dims_m"] = json_vec(mp.principal_dims_m);
  j["equivalent_diameter_m"] = mp.equivalent_diameter_m;
  j["obb_dims_m"] = json_vec(obb.dims_m);
  j["obb_axes"] = json_mat(obb.axes);
  j["obb_centre_m"] = json_vec(obb.centre_m);
  j["elongation"] = d.elongation;
  j["flatness"] = d.flatness;
  j["sphericity"] = d.sphericity;
  j["convexity"] = d.convexity;
  j["shape_class"] = shapefit::shape_class_name(d.shape_class);
  j["repairs"] = changes;
  return j;
}

void print_human(const nlohmann::json& j) {
  const auto& dims = j["principal_dims_m"];
  std::printf("%s\n  %d vertices, %d faces; closed, manifold, oriented, 1 component\n",
              j["file"].get<std::string>().c_str(), j["vertices"].get<int>(),
              j["faces"].get<int>());
  std::printf("  volume %.6g cm3, area %.6g cm2, d_eq %.4g mm\n",
              j["volume_m3"].get<double>() * 1e6, j["area_m2"].get<double>() * 1e4,
              j["equivalent_diameter_m"].get<double>() * 1e3);
  std::printf("  L x I x S %.4g x %.4g x %.4g mm (inertia axes); I/L %.3f, S/I %.3f: %s\n",
              dims[0].get<double>() * 1e3, dims[1].get<double>() * 1e3, dims[2].get<double>() * 1e3,
              j["elongation"].get<double>(), j["flatness"].get<double>(),
              j["shape_class"].get<std::string>().c_str());
  std::printf("  sphericity %.3f, convexity %.3f\n", j["sphericity"].get<double>(),
              j["convexity"].get<double>());
}

}  // namespace

Runner add_inspect(CLI::App& app) {
  auto a = std::make_shared<InspectArgs>();
  CLI::App* sub = app.add_subcommand("inspect", "Load, check and measure scan files");
  sub->add_option("files", a->files, "mesh files (.stl .ply .obj .off)")->required();
  sub->add_option("--unit", a->unit, "unit of the files' coordinates: um, mm, cm, m or in (default mm)");
  sub->add_flag("--repair", a->repair, "repair meshes that fail a check, and say what changed");
  sub->add_option("--decimate", a->decimate, "decimate to at most this many faces first");
  sub->add_flag("--json", a->json, "one JSON object per file per line");
  return [a]() {
    meshio::Unit unit;
    try {
      unit = meshio::parse_unit(a->unit);
    } catch (const meshio::MeshError& e) {
      print_error("--unit", e.what(), e.hint());
      return kExitBadInput;
    }
    if (a->decimate != 0 && a->decimate < 4) {
      print_error("--decimate", "target must be at least 4 faces", "e.g. --decimate 5000");
      return kExitBadInput;
    }
    int failed = 0;
    for (const std::string& f : a->files) {
      try {
        const nlohmann::json j = inspect_one(f, *a, unit);
        if (a->json)
          std::cout << j.dump() << "\n";
        else
          print_human(j);
        std::cout.flush();
      } catch (const meshio::MeshError& e) {
        print_error(f, e.what(), e.hint());
        ++failed;
      } catch (const std::exception& e) {
        print_error(f, std::string("could not be processed: ") + e.what(),
                    "please report this file");
        ++failed;
      }
    }
    return failed ? kExitBadInput : kExitOk;
  };
}

}  // namespace rockclump_cli
