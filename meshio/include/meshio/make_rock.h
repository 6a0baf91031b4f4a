// A seeded generator of angular crushed-rock meshes, for the embedded default data set and for
// tests that need rock-like shapes without real scans.
#pragma once
#include <cstdint>

#include "meshio/Mesh.h"

namespace meshio {

struct RockShape {
  double elongation = 0.8;  // target I/L
  double flatness = 0.8;    // target S/I
  double equivalent_diameter_m = 0.032;
  int hull_points = 40;  // more points: more, smaller facets
  double jitter = 0.25;  // radial jitter of the hull points, fraction of the radius
  int subdivisions = 2;  // planar 1-to-4 splits: same shape, vertices spread over facets
};

// Inputs: shape; seed. Output: a closed, outward, convex triangle mesh (m) centred at the origin
//   with axes in a random orientation: the convex hull (CGAL convex_hull_3) of hull_points
//   random directions on the ellipsoid (1, elongation, elongation*flatness), each pulled in by
//   up to `jitter`, then scaled to the equivalent diameter. Crushed aggregate is close to convex
//   and angular; the hull gives planar facets with sharp edges. The facets are then split
//   1-to-4 `subdivisions` times without moving any point, so that vertex-based measures (the
//   clump fit's surface distance) see the facets and not just the corners. Deterministic.
Mesh make_rock(const RockShape& shape, uint64_t seed);

}  // namespace meshio
