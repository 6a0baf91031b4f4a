// The triangle mesh handed along the pipeline: a plain value, SI units.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <string>

namespace meshio {

// Vertices as rows, metres. Double precision throughout.
using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
// Triangles as rows of vertex indices (counter-clockwise seen from outside when oriented).
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

// What check_mesh found. Counts, not just flags, so a message can say how bad it is.
struct MeshChecks {
  int boundary_edges = 0;            // edges used by exactly one face (holes)
  int non_manifold_edges = 0;        // edges used by three or more faces
  int non_manifold_vertices = 0;     // vertices whose faces form more than one fan
  int misoriented_edges = 0;         // interior edges whose two faces traverse it the same way
  int degenerate_faces = 0;          // repeated index or zero area
  int components = 0;                // edge-connected face components
  int self_intersecting_pairs = -1;  // face pairs that intersect; -1 = not checked
  double signed_volume_m3 = 0.0;     // divergence-theorem volume; < 0 means inside-out
  double bbox_diagonal_m = 0.0;      // size scale for the flatness test

  bool closed() const { return boundary_edges == 0; }
  bool manifold() const { return non_manifold_edges == 0 && non_manifold_vertices == 0; }
  bool oriented() const { return misoriented_edges == 0; }
  bool outward() const { return signed_volume_m3 > 0.0; }
  // Encloses no volume: |V| below 1e-9 of the bounding box's diagonal cubed.
  bool flat() const {
    return !(std::abs(signed_volume_m3) >
             1e-9 * bbox_diagonal_m * bbox_diagonal_m * bbox_diagonal_m);
  }
  bool self_intersecting() const { return self_intersecting_pairs > 0; }
};

struct Mesh {
  Vertices V;   // n x 3, metres
  Triangles F;  // m x 3, indices into V
};

}  // namespace meshio
