#include "meshio/save_mesh.h"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "meshio/mesh_error.h"

namespace meshio {

void save_mesh(const Mesh& mesh, const std::string& path, Unit unit) {
  namespace fs = std::filesystem;
  const std::string ext = fs::path(path).extension().string();
  if (ext != ".stl" && ext != ".off")
    throw MeshError("cannot write '" + ext + "' files", "write .stl or .off");
  const double s = 1.0 / metres_per_unit(unit);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw MeshError("cannot be written", "check that the folder exists and is writable");
    if (ext == ".stl") {
      char header[80] = {};
      std::snprintf(header, sizeof header, "rockclump binary STL, unit %s",
                    unit_name(unit).c_str());
      out.write(header, 80);
      const uint32_t n = static_cast<uint32_t>(mesh.F.rows());
      out.write(reinterpret_cast<const char*>(&n), 4);
      for (int f = 0; f < mesh.F.rows(); ++f) {
        const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                              c = mesh.V.row(mesh.F(f, 2));
        const Eigen::Vector3d nrm = (b - a).cross(c - a).normalized();
        float rec[12];
        for (int k = 0; k < 3; ++k) {
          rec[k] = static_cast<float>(nrm[k]);
          rec[3 + k] = static_cast<float>(a[k] * s);
          rec[6 + k] = static_cast<float>(b[k] * s);
          rec[9 + k] = static_cast<float>(c[k] * s);
        }
        out.write(reinterpret_cast<const char*>(rec), sizeof rec);
        const uint16_t attr = 0;
        out.write(reinterpret_cast<const char*>(&attr), 2);
      }
    } else {
      out.precision(17);
      out << "OFF\n" << mesh.V.rows() << " " << mesh.F.rows() << " 0\n";
      for (int i = 0; i < mesh.V.rows(); ++i)
        out << mesh.V(i, 0) * s << " " << mesh.V(i, 1) * s << " " << mesh.V(i, 2) * s << "\n";
      for (int f = 0; f < mesh.F.rows(); ++f)
        out << "3 " << mesh.F(f, 0) << " " << mesh.F(f, 1) << " " << mesh.F(f, 2) << "\n";
    }
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw MeshError("could not be written completely", "is the disk full?");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw MeshError("could not be written: " + ec.message(), "check the folder's permissions");
  }
}

}  // namespace meshio
