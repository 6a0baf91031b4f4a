#include "pictures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "cli_common.h"
#include "clumplib/atomic_write.h"
#include "library_builder.h"

namespace rockclump_cli {

namespace fs = std::filesystem;

std::string render_povray(const fs::path& dir, const std::string& stem, const std::string& scene,
                          const clumplib::PictureSize& size) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "cannot create " + dir.string() + ": " + ec.message();
  clumplib::atomic_write((dir / (stem + ".pov")).string(), scene);
  fs::remove(dir / (stem + ".png"), ec);
  // POV-Ray's I/O restrictions allow the current folder, hence the cd.
  const std::string cmd = "cd " + shell_quoted(dir.string()) + " && povray " +
                          shell_quoted("+I" + stem + ".pov") + " " +
                          shell_quoted("+O" + stem + ".tmp.png") + " +FN +W" +
                          std::to_string(size.width_px) + " +H" + std::to_string(size.height_px) +
                          " +A0.3 -D -V >" + shell_quoted(stem + ".log") + " 2>&1";
  if (std::system(cmd.c_str()) != 0 || !fs::exists(dir / (stem + ".tmp.png")))
    return "POV-Ray could not render " + (dir / (stem + ".pov")).string() +
           " (is the povray package installed? see " + (dir / (stem + ".log")).string() + ")";
  fs::rename(dir / (stem + ".tmp.png"), dir / (stem + ".png"), ec);
  return ec ? "cannot write " + (dir / (stem + ".png")).string() + ": " + ec.message() : "";
}

std::vector<ClumpPicture> render_clump_pictures(const clumplib::Library& lib, const fs::path& dir) {
  std::map<std::string, std::vector<const clumplib::Template*>> by_class;
  for (const auto& t : lib.templates) by_class[t.shape_class].push_back(&t);
  std::vector<const clumplib::Template*> chosen;
  for (const char* c : {"equant", "long", "flat", "intermediate"}) {
    auto it = by_class.find(c);
    if (it == by_class.end()) continue;
    auto v = it->second;
    std::sort(v.begin(), v.end(),
              [](auto* a, auto* b) { return a->equivalent_diameter_m < b->equivalent_diameter_m; });
    chosen.push_back(v[v.size() / 2]);
  }
  clumplib::ExportOptions meshes;
  attach_meshes(lib, meshes);
  std::vector<ClumpPicture> out;
  for (const auto* t : chosen) {
    ClumpPicture p{t->name, t->shape_class, {}, {}, {}, {}};
    for (int n : lib.fit.spheres)
      if (const auto* c = t->with_spheres(n)) {
        p.spheres.push_back(n);
        p.missing_plus_excess_pct.push_back(c->clump.metrics.missing_volume_pct +
                                            c->clump.metrics.excess_volume_pct);
      }
    try {
      const auto m = meshes.meshes.find(t->name);
      const clumplib::SourceMesh rock =
          m == meshes.meshes.end() ? clumplib::SourceMesh{} : m->second;
      const clumplib::PictureSize size{1200, 330};
      p.error = render_povray(dir, t->name, clumplib::povray_clump_scene(*t, rock, p.spheres, size),
                              size);
      if (p.error.empty()) p.png = dir / (t->name + ".png");
    } catch (const std::exception& e) {
      p.error = e.what();
    }
    out.push_back(p);
  }
  return out;
}

namespace {

// Our own snapshot format (dem/src/output.cpp): POINTS, then SCALARS radius_m and body.
bool read_snapshot(const fs::path& file, std::vector<clumplib::SnapshotSphere>& out) {
  std::ifstream in(file);
  std::string word;
  size_t n = 0;
  while (in >> word && word != "POINTS") {
  }
  if (!(in >> n >> word) || n > 10000000) return false;
  out.resize(n);
  for (auto& s : out)
    if (!(in >> s.centre_m.x() >> s.centre_m.y() >> s.centre_m.z())) return false;
  while (in >> word && word != "radius_m") {
  }
  in >> word >> word >> word;  // double 1 LOOKUP_TABLE
  in >> word;                  // default
  for (auto& s : out)
    if (!(in >> s.radius_m)) return false;
  while (in >> word && word != "body") {
  }
  in >> word >> word >> word >> word;  // int 1 LOOKUP_TABLE default
  for (auto& s : out)
    if (!(in >> s.body)) return false;
  return true;
}

// The walls beside a snapshot (NAME_walls.vtk: points, then POLYGONS of three); false when the
// file is not of that form.
bool read_walls(const fs::path& file, std::vector<std::array<Eigen::Vector3d, 3>>& out) {
  std::ifstream in(file);
  std::string word;
  size_t n = 0, tris = 0, ints = 0;
  while (in >> word && word != "POINTS") {
  }
  if (!(in >> n >> word) || n > 10000000) return false;
  std::vector<Eigen::Vector3d> p(n);
  for (auto& x : p)
    if (!(in >> x.x() >> x.y() >> x.z())) return false;
  if (!(in >> word) || word != "POLYGONS" || !(in >> tris >> ints) || ints != 4 * tris)
    return n == 0;
  for (size_t i = 0; i < tris; ++i) {
    size_t k, a, b, c;
    if (!(in >> k >> a >> b >> c) || k != 3 || a >= n || b >= n || c >= n) return false;
    out.push_back({p[a], p[b], p[c]});
  }
  return true;
}

}  // namespace

std::string render_snapshot_picture(const fs::path& last, const fs::path& dir,
                                    const std::string& stem, const Eigen::Vector3d& view,
                                    bool with_walls) {
  if (!fs::exists(last)) return last.string() + ": no such snapshot";
  std::vector<clumplib::SnapshotSphere> spheres;
  if (!read_snapshot(last, spheres) || spheres.empty())
    return last.string() + ": not a snapshot rockclump wrote";
  std::vector<std::array<Eigen::Vector3d, 3>> walls;
  const fs::path wall_file = last.parent_path() / (last.stem().string() + "_walls.vtk");
  if (with_walls && fs::exists(wall_file) && !read_walls(wall_file, walls))
    return wall_file.string() + ": not a wall snapshot rockclump wrote";
  const clumplib::PictureSize size{900, 600};
  return render_povray(dir, stem, clumplib::povray_snapshot_scene(spheres, walls, size, view),
                       size);
}

}  // namespace rockclump_cli
