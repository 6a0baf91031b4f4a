// Repair a scan with CGAL Polygon_mesh_processing and say what was changed.
#pragma once
#include <string>
#include <vector>

#include "meshio/Mesh.h"

namespace meshio {

struct RepairOptions {
  // Holes with at most this many boundary edges are filled (larger ones are real damage).
  int max_hole_edges = 200;
};

// Inputs: mesh (welded, m). Output: the repaired mesh; `changes` receives one line per action
//   ("stitched 3 border edges", "dropped 2 degenerate faces", "reversed orientation", ...),
//   empty when nothing had to change. Steps: repair the polygon soup (duplicate points,
//   degenerate polygons), orient it, stitch borders, drop degenerate faces, fill small holes,
//   keep the largest component, orient outward.
Mesh repair_mesh(const Mesh& mesh, std::vector<std::string>& changes,
                 const RepairOptions& options = {});

}  // namespace meshio
