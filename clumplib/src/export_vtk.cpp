// VTK XML PolyData (.vtp, ASCII) for ParaView: per template its spheres (points with a radius
// array; apply a Glyph filter with sphere glyphs scaled by `radius`) and, when the source mesh is
// given, the rock's surface. Both are in the library's body frame (origin at the rock's centre
// of mass, axes along its principal axes), so they overlay. gallery.vtp lays every template's
// spheres out on a grid for a first look; library.vtm opens them all at once.
#include <cmath>
#include <sstream>

#include "export_common.h"

namespace clumplib::detail {

namespace {

std::string polydata(const std::vector<Eigen::Vector3d>& points, const std::vector<double>* radius,
                     const std::vector<int>* tmpl,
                     const std::vector<std::array<int, 3>>* triangles) {
  std::ostringstream o;
  const size_t n = points.size();
  const size_t nt = triangles ? triangles->size() : 0;
  o << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n"
    << "<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << (triangles ? 0 : n)
    << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" << nt << "\">\n";
  if (radius) {
    o << "<PointData Scalars=\"radius\">\n"
      << "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
    for (double r : *radius) o << num(r) << "\n";
    o << "</DataArray>\n";
    if (tmpl) {
      o << "<DataArray type=\"Int32\" Name=\"template\" format=\"ascii\">\n";
      for (int k : *tmpl) o << k << "\n";
      o << "</DataArray>\n";
    }
    o << "</PointData>\n";
  }
  o << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : points) o << num(p.x()) << " " << num(p.y()) << " " << num(p.z()) << "\n";
  o << "</DataArray>\n</Points>\n";
  const char* cell = triangles ? "Polys" : "Verts";
  o << "<" << cell << ">\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  if (triangles)
    for (const auto& t : *triangles) o << t[0] << " " << t[1] << " " << t[2] << "\n";
  else
    for (size_t i = 0; i < n; ++i) o << i << "\n";
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  const size_t cells = triangles ? nt : n, per = triangles ? 3 : 1;
  for (size_t i = 0; i < cells; ++i) o << (i + 1) * per << "\n";
  o << "</DataArray>\n</" << cell << ">\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return o.str();
}

}  // namespace

std::vector<ExportedFile> export_vtk(const Library& lib, const ExportOptions& opt,
                                     const std::vector<ExportTemplate>& ts) {
  (void)lib;
  std::vector<ExportedFile> files;
  std::ostringstream vtm;
  vtm << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\">\n<vtkMultiBlockDataSet>\n";
  std::vector<Eigen::Vector3d> gp;
  std::vector<double> gr;
  std::vector<int> gt;
  double pitch = 0;
  for (const auto& t : ts) pitch = std::max(pitch, 2.5 * t.bounding_radius_m);
  const int per_row = std::max(1, static_cast<int>(std::ceil(std::sqrt(ts.size()))));
  int block = 0;
  for (size_t k = 0; k < ts.size(); ++k) {
    const auto& t = ts[k];
    const TemplateClump* tc = t.source->with_spheres(opt.spheres);
    std::vector<Eigen::Vector3d> pts;
    std::vector<double> rad;
    for (const Sphere& s : tc->clump.spheres) pts.push_back(s.centre_m), rad.push_back(s.radius_m);
    const std::string sname = t.id + "_spheres.vtp";
    files.push_back({sname, polydata(pts, &rad, nullptr, nullptr)});
    vtm << "<DataSet index=\"" << block++ << "\" name=\"" << t.id << " spheres\" file=\"" << sname
        << "\"/>\n";
    const Eigen::Vector3d offset(pitch * (k % per_row), pitch * (k / per_row), 0);
    for (size_t i = 0; i < pts.size(); ++i)
      gp.push_back(pts[i] + offset), gr.push_back(rad[i]), gt.push_back(static_cast<int>(k));
    const auto m = opt.meshes.find(t.source->name);
    if (m == opt.meshes.end()) continue;
    // Scan frame to body frame: x_body = R^T (x_scan - t).
    std::vector<Eigen::Vector3d> v;
    for (const auto& x : m->second.vertices_m)
      v.push_back(tc->clump.rotation.transpose() * (x - tc->clump.translation_m));
    const std::string mname = t.id + "_mesh.vtp";
    files.push_back({mname, polydata(v, nullptr, nullptr, &m->second.triangles)});
    vtm << "<DataSet index=\"" << block++ << "\" name=\"" << t.id << " mesh\" file=\"" << mname
        << "\"/>\n";
  }
  vtm << "</vtkMultiBlockDataSet>\n</VTKFile>\n";
  files.push_back({"library.vtm", vtm.str()});
  files.push_back({"gallery.vtp", polydata(gp, &gr, &gt, nullptr)});
  return files;
}

}  // namespace clumplib::detail
