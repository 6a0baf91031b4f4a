// Read a surface scan (STL ascii/binary, PLY ascii/binary float or double, OBJ, OFF) through
// assimp.
#pragma once
#include <string>

#include "meshio/Mesh.h"
#include "meshio/units.h"

namespace meshio {

// Inputs: path to a file; unit the file's coordinates are in.
// Output: the mesh in metres, polygons triangulated, coincident vertices welded
//   (weld_vertices), unreferenced vertices dropped. Topology is not checked here (check_mesh).
// Throws MeshError when the file is missing, a directory, empty, of an unknown extension,
//   truncated, claims more elements than it can hold, has NaN/Inf coordinates or indices out
//   of range. The header sizes are checked before assimp allocates anything.
Mesh load_mesh(const std::string& path, Unit unit = Unit::mm);

// The same from bytes in memory; ext is the format ("stl", "ply", "obj", "off").
// Used by the fuzz target and by load_mesh itself.
Mesh load_mesh_from_memory(const std::string& bytes, const std::string& ext, Unit unit = Unit::mm);

}  // namespace meshio
