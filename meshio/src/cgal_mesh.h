// Internal: conversion between meshio::Mesh and CGAL::Surface_mesh (not a public header).
#pragma once
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

#include "meshio/Mesh.h"

namespace meshio::detail {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

struct Soup {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
};

Soup to_soup(const Mesh& mesh);
Mesh from_soup(const Soup& soup);
Mesh from_surface_mesh(const SurfaceMesh& sm);
// True when the triangles form a valid halfedge mesh (manifold, consistently oriented).
bool is_polygon_mesh(const Mesh& mesh);
// Builds a Surface_mesh; if the soup is not a valid polygon mesh (non-manifold), orients a
// copy first, which duplicates non-manifold vertices.
SurfaceMesh to_surface_mesh(const Mesh& mesh);

}  // namespace meshio::detail
