// Write a mesh as binary STL or ASCII OFF, atomically (temporary file, then rename).
#pragma once
#include <string>

#include "meshio/Mesh.h"
#include "meshio/units.h"

namespace meshio {

// Inputs: mesh (m); path ending .stl or .off; unit to write coordinates in.
// Throws MeshError when the file cannot be written; never leaves a partial file at path.
void save_mesh(const Mesh& mesh, const std::string& path, Unit unit = Unit::mm);

}  // namespace meshio
