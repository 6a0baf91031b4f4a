#include "library_builder.h"

#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>

#include "clumplib/library_io.h"
#include "json_params.h"
#include "meshio/check_mesh.h"
#include "meshio/load_mesh.h"
#include "meshio/mesh_error.h"
#include "shapefit/make_template.h"

namespace rockclump_cli {
namespace fs = std::filesystem;

std::vector<std::string> expand_scan_paths(const std::vector<std::string>& paths) {
  auto is_mesh = [](const fs::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), ::tolower);
    return e == ".stl" || e == ".ply" || e == ".obj" || e == ".off";
  };
  std::vector<std::string> out;
  for (const std::string& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> in;
      for (const auto& e : fs::recursive_directory_iterator(p, ec))
        if (e.is_regular_file() && is_mesh(e.path())) in.push_back(e.path().string());
      std::sort(in.begin(), in.end());
      out.insert(out.end(), in.begin(), in.end());
    } else {
      out.push_back(p);
    }
  }
  return out;
}

clumplib::Library build_library(const std::vector<std::string>& files, meshio::Unit unit,
                                const std::vector<int>& Ns, double density,
                                std::vector<std::string>& errors) {
  std::vector<std::unique_ptr<clumplib::Template>> done(files.size());
  errors.assign(files.size(), "");
  std::atomic<int> finished{0};
  std::mutex print;
  const bool tty = isatty(fileno(stderr));
  shapefit::FitOptions o;
  o.density_kg_m3 = density;
  tbb::parallel_for(size_t(0), files.size(), [&](size_t i) {
    try {
      const meshio::Mesh m = meshio::load_mesh(files[i], unit);
      meshio::require_solid(meshio::check_mesh(m));
      char hash[32];
      std::snprintf(hash, sizeof hash, "fnv1a64:%016llx",
                    static_cast<unsigned long long>(file_fingerprint(files[i])));
      done[i] = std::make_unique<clumplib::Template>(shapefit::make_template(
          m, fs::path(files[i]).stem().string(), files[i], hash, meshio::unit_name(unit), Ns, o));
    } catch (const meshio::MeshError& e) {
      errors[i] = std::string(e.what()) + (e.hint().empty() ? "" : " (" + e.hint() + ")");
    } catch (const std::exception& e) {
      errors[i] = std::string("could not be fitted: ") + e.what();
    }
    const int k = ++finished;
    std::lock_guard<std::mutex> lock(print);
    if (tty) {
      const int width = 30, filled = static_cast<int>(width * k / files.size());
      std::fprintf(stderr, "\r  fitting [%s%s] %d/%zu", std::string(filled, '#').c_str(),
                   std::string(width - filled, ' ').c_str(), k, files.size());
    } else {
      std::fprintf(stderr, "[%d/%zu] %s%s\n", k, files.size(), files[i].c_str(),
                   errors[i].empty() ? "" : " (failed)");
    }
  });
  if (tty) std::fprintf(stderr, "\n");
  clumplib::Library L;
  L.particle_density_kg_m3 = density;
  L.fit.spheres = Ns;
  L.fit.init = shapefit::init_method_name(o.init.method);
  L.fit.seed = o.init.seed;
  L.fit.volume_rel_tol = o.volume_rel_tol;
  for (size_t i = 0; i < files.size(); ++i)
    if (done[i]) L.templates.push_back(*done[i]);
  L.classes = clumplib::class_statistics(L.templates);
  return L;
}

void attach_meshes(const clumplib::Library& L, clumplib::ExportOptions& opt) {
  for (const auto& t : L.templates) {
    try {
      const meshio::Mesh m = meshio::load_mesh(t.source, meshio::parse_unit(t.unit));
      clumplib::SourceMesh sm;
      for (Eigen::Index i = 0; i < m.V.rows(); ++i) sm.vertices_m.push_back(m.V.row(i).transpose());
      for (Eigen::Index i = 0; i < m.F.rows(); ++i)
        sm.triangles.push_back({m.F(i, 0), m.F(i, 1), m.F(i, 2)});
      opt.meshes[t.name] = std::move(sm);
    } catch (const meshio::MeshError& e) {
      std::cerr << "note: " << t.source << ": source mesh not exported: " << e.what() << "\n";
    }
  }
}

std::vector<std::string> write_exports(const clumplib::Library& L, const std::string& dir) {
  std::vector<std::string> failed;
  std::vector<std::pair<clumplib::ExportTarget, int>> jobs;
  for (auto t : {clumplib::ExportTarget::liggghts, clumplib::ExportTarget::lammps,
                 clumplib::ExportTarget::yade, clumplib::ExportTarget::pfc3d})
    jobs.push_back({t, 10});
  for (int n : L.fit.spheres) jobs.push_back({clumplib::ExportTarget::vtk, n});
  clumplib::ExportOptions vtk;
  attach_meshes(L, vtk);
  for (const auto& [target, n] : jobs) {
    clumplib::ExportOptions opt =
        target == clumplib::ExportTarget::vtk ? vtk : clumplib::ExportOptions{};
    opt.spheres = n;
    const std::string name = clumplib::export_target_name(target) + "_n" + std::to_string(n);
    try {
      clumplib::write_export((std::filesystem::path(dir) / name).string(),
                             clumplib::export_library(L, target, opt));
    } catch (const std::exception& e) {
      std::cerr << "error: " << name << ": " << e.what() << "\n";
      failed.push_back(name + ": " + e.what());
    }
  }
  return failed;
}

}  // namespace rockclump_cli
