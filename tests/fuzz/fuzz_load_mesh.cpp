// libFuzzer target over the mesh loaders: the first byte picks the format, the rest is the file.
// Any input must end in a mesh or a MeshError: never a crash, a hang or a huge allocation.
#include <cstddef>
#include <cstdint>
#include <string>

#include "meshio/check_mesh.h"
#include "meshio/load_mesh.h"
#include "meshio/mass_properties.h"
#include "meshio/mesh_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* kExt[] = {"stl", "ply", "obj", "off"};
  const std::string ext = kExt[data[0] % 4];
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const meshio::Mesh m = meshio::load_mesh_from_memory(bytes, ext, meshio::Unit::mm);
    const meshio::MeshChecks c = meshio::check_mesh(m, m.F.rows() < 5000);
    try {
      meshio::require_solid(c);
      (void)meshio::mass_properties(m);
    } catch (const meshio::MeshError&) {
    }
  } catch (const meshio::MeshError&) {
  }
  return 0;
}
