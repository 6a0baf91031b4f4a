#include "clumplib/povray_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace clumplib {
namespace {

constexpr double kMm = 1e3;  // scene units per metre

std::string v3(const Eigen::Vector3d& p) {
  char b[96];
  std::snprintf(b, sizeof b, "<%.4f,%.4f,%.4f>", p.x() * kMm, p.y() * kMm, p.z() * kMm);
  return b;
}

// A muted qualitative palette (ColorBrewer Set2), so neighbouring spheres or bodies differ.
const std::array<Eigen::Vector3d, 8> kPalette = {
    Eigen::Vector3d(0.40, 0.76, 0.65), Eigen::Vector3d(0.99, 0.55, 0.38),
    Eigen::Vector3d(0.55, 0.63, 0.80), Eigen::Vector3d(0.91, 0.54, 0.76),
    Eigen::Vector3d(0.65, 0.85, 0.33), Eigen::Vector3d(1.00, 0.85, 0.18),
    Eigen::Vector3d(0.90, 0.77, 0.58), Eigen::Vector3d(0.70, 0.70, 0.70)};

std::string colour(int k) {
  const auto& c = kPalette[static_cast<size_t>(k) % kPalette.size()];
  char b[64];
  std::snprintf(b, sizeof b, "rgb <%.3f,%.3f,%.3f>", c.x(), c.y(), c.z());
  return b;
}

// Header: z up in a right-handed frame (POV-Ray is left-handed, hence right -x), an orthographic
// camera along `view` framing a box of the given width and height around `centre`.
std::string header(const Eigen::Vector3d& centre, const Eigen::Vector3d& view, double width_m,
                   double height_m, const PictureSize& size) {
  const double aspect = static_cast<double>(size.width_px) / size.height_px;
  double w = width_m, h = height_m;
  if (w / h < aspect)
    w = h * aspect;
  else
    h = w / aspect;
  const double dist = 4 * std::max(w, h);
  const Eigen::Vector3d eye = centre - dist * view.normalized();
  std::ostringstream o;
  o << "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n"
    << "background { rgb <1,1,1> }\n"
    << "camera { orthographic location " << v3(eye) << " look_at " << v3(centre)
    << " sky <0,0,1> right -x*" << w * kMm << " up y*" << h * kMm << " }\n"
    << "light_source { " << v3(eye + dist * Eigen::Vector3d(-0.6, 0.2, 1.2))
    << " color rgb 0.95 }\n"
    << "light_source { " << v3(eye + dist * Eigen::Vector3d(0.8, -0.3, 0.2))
    << " color rgb 0.45 shadowless }\n";
  return o.str();
}

const char* kFinish = "finish { ambient 0.12 diffuse 0.75 specular 0.15 roughness 0.05 }";

}  // namespace

std::string povray_clump_scene(const Template& t, const SourceMesh& rock_m,
                               const std::vector<int>& spheres, const PictureSize& size) {
  std::vector<const TemplateClump*> cs;
  for (int n : spheres) {
    const TemplateClump* c = t.with_spheres(n);
    if (!c)
      throw ExportError(t.name + ": the library has no clump with " + std::to_string(n) +
                        " spheres");
    cs.push_back(c);
  }
  if (cs.empty()) throw ExportError(t.name + ": no clump to draw");
  const Clump& frame = cs.front()->clump;  // every N shares the template's body frame
  // The rock in the body frame: x_body = R^T (x_scan - t).
  std::vector<Eigen::Vector3d> rock;
  for (const auto& x : rock_m.vertices_m)
    rock.push_back(frame.rotation.transpose() * (x - frame.translation_m));
  double radius = 0;
  for (const auto& p : rock) radius = std::max(radius, p.norm());
  for (const auto* c : cs)
    for (const auto& s : c->clump.spheres)
      radius = std::max(radius, s.centre_m.norm() + s.radius_m);
  const double pitch = 2.2 * radius;
  const int panels = static_cast<int>(cs.size()) + (rock.empty() ? 0 : 1);
  const Eigen::Vector3d centre(0.5 * pitch * (panels - 1), 0, 0);
  std::ostringstream o;
  o << "// " << t.name << ": the scan and its clumps, body frame, mm\n"
    << header(centre, Eigen::Vector3d(0, 1, -0.5), pitch * panels, 2.1 * radius, size);
  int panel = 0;
  if (!rock.empty()) {
    o << "mesh2 {\n vertex_vectors { " << rock.size();
    for (const auto& p : rock) o << ",\n  " << v3(p);
    o << " }\n face_indices { " << rock_m.triangles.size();
    for (const auto& f : rock_m.triangles)
      o << ",\n  <" << f[0] << "," << f[1] << "," << f[2] << ">";
    o << " }\n texture { pigment { rgb <0.66,0.61,0.55> } " << kFinish << " }\n}\n";
    ++panel;
  }
  for (const auto* c : cs) {
    const Eigen::Vector3d shift(pitch * panel++, 0, 0);
    o << "union { // " << c->spheres << " spheres\n";
    int k = 0;
    for (const auto& s : c->clump.spheres)
      o << " sphere { " << v3(s.centre_m + shift) << ", " << s.radius_m * kMm
        << " texture { pigment { " << colour(k++) << " } " << kFinish << " } }\n";
    o << "}\n";
  }
  return o.str();
}

std::string povray_snapshot_scene(const std::vector<SnapshotSphere>& spheres,
                                  const std::vector<std::array<Eigen::Vector3d, 3>>& walls_m,
                                  const PictureSize& size, const Eigen::Vector3d& view) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& s : spheres) {
    lo = lo.cwiseMin(s.centre_m - Eigen::Vector3d::Constant(s.radius_m));
    hi = hi.cwiseMax(s.centre_m + Eigen::Vector3d::Constant(s.radius_m));
  }
  if (spheres.empty()) lo = hi = Eigen::Vector3d::Zero();
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double extent = std::max({(hi - lo).maxCoeff(), 1e-3});
  std::ostringstream o;
  o << "// a DEM snapshot: " << spheres.size() << " spheres, world frame, mm\n"
    << header(centre, view, 1.25 * extent, 1.0 * extent, size) << "plane { z, " << lo.z() * kMm
    << " texture { pigment { rgb <0.93,0.93,0.90> } finish { ambient 0.2 diffuse 0.7 } } }\n";
  for (const auto& s : spheres)
    o << "sphere { " << v3(s.centre_m) << ", " << s.radius_m * kMm << " texture { pigment { "
      << colour(s.body) << " } " << kFinish << " } }\n";
  if (!walls_m.empty()) {
    o << "mesh {\n";
    for (const auto& w : walls_m)
      o << " triangle { " << v3(w[0]) << ", " << v3(w[1]) << ", " << v3(w[2]) << " }\n";
    o << " texture { pigment { rgbt <0.6,0.7,0.85,0.8> } finish { ambient 0.3 diffuse 0.3 } }\n}\n";
  }
  return o.str();
}

}  // namespace clumplib
