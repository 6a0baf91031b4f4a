#include "meshio/check_mesh.h"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "cgal_mesh.h"
#include "meshio/mesh_error.h"

namespace meshio {
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

struct EdgeUse {
  int count = 0;
  int forward = 0;  // traversals from the lower to the higher vertex index
  int first_face = -1;
};

uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
}

}  // namespace

MeshChecks check_mesh(const Mesh& mesh, bool check_self_intersections) {
  MeshChecks c;
  const int nf = static_cast<int>(mesh.F.rows());
  const int nv = static_cast<int>(mesh.V.rows());
  if (nf == 0) return c;

  // Edge uses: the basis of the closed, manifold and orientation checks.
  std::unordered_map<uint64_t, EdgeUse> edges;
  edges.reserve(3 * static_cast<size_t>(nf));
  UnionFind faces(nf);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      if (a == b) continue;
      EdgeUse& e = edges[edge_key(a, b)];
      ++e.count;
      if (a < b) ++e.forward;
      if (e.first_face < 0)
        e.first_face = f;
      else
        faces.unite(f, e.first_face);
    }
  for (const auto& [key, e] : edges) {
    if (e.count == 1) ++c.boundary_edges;
    if (e.count > 2) ++c.non_manifold_edges;
    if (e.count == 2 && e.forward != 1) ++c.misoriented_edges;
  }
  for (int f = 0; f < nf; ++f)
    if (faces.find(f) == f) ++c.components;

  // Non-manifold vertices: the faces around a vertex must form a single fan, i.e. be connected
  // through edges incident to that vertex.
  std::vector<std::vector<int>> around(nv);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) around[mesh.F(f, k)].push_back(f);
  for (int v = 0; v < nv; ++v) {
    const auto& fs = around[v];
    if (fs.size() < 2) continue;
    UnionFind fan(static_cast<int>(fs.size()));
    std::unordered_map<int, int> via;  // other vertex -> a local face using edge (v, other)
    for (int i = 0; i < static_cast<int>(fs.size()); ++i)
      for (int k = 0; k < 3; ++k) {
        const int o = mesh.F(fs[i], k);
        if (o == v) continue;
        auto [it, inserted] = via.emplace(o, i);
        if (!inserted) fan.unite(i, it->second);
      }
    int fans = 0;
    for (int i = 0; i < static_cast<int>(fs.size()); ++i)
      if (fan.find(i) == i) ++fans;
    if (fans > 1) ++c.non_manifold_vertices;
  }

  // Degenerate faces and the signed volume, taken about the first vertex to limit cancellation.
  const Eigen::RowVector3d r = mesh.V.row(0);
  double vol6 = 0;
  for (int f = 0; f < nf; ++f) {
    const int i = mesh.F(f, 0), j = mesh.F(f, 1), k = mesh.F(f, 2);
    const Eigen::Vector3d a = (mesh.V.row(i) - r).transpose(), b = (mesh.V.row(j) - r).transpose(),
                          d = (mesh.V.row(k) - r).transpose();
    vol6 += a.dot(b.cross(d));
    const Eigen::Vector3d e1 = b - a, e2 = d - a;
    const double longest2 = std::max({e1.squaredNorm(), e2.squaredNorm(), (d - b).squaredNorm()});
    if (i == j || j == k || i == k || e1.cross(e2).norm() <= 1e-12 * longest2) ++c.degenerate_faces;
  }
  c.signed_volume_m3 = vol6 / 6.0;
  c.bbox_diagonal_m = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();

  // Only a valid halfedge mesh is tested for self-intersections: anything else is refused by
  // require_solid before the question matters, and orienting a broken soup first can hang.
  if (check_self_intersections && c.manifold() && c.oriented() && c.degenerate_faces == 0 &&
      detail::is_polygon_mesh(mesh)) {
    detail::SurfaceMesh sm = detail::to_surface_mesh(mesh);
    std::vector<std::pair<detail::SurfaceMesh::Face_index, detail::SurfaceMesh::Face_index>> pairs;
    CGAL::Polygon_mesh_processing::self_intersections(sm, std::back_inserter(pairs));
    c.self_intersecting_pairs = static_cast<int>(pairs.size());
  }
  return c;
}

void require_solid(const MeshChecks& c) {
  std::ostringstream m;
  if (c.components == 0) throw MeshError("mesh has no faces", "the scan is empty");
  if (!c.manifold()) {
    m << "mesh is not manifold:";
    if (c.non_manifold_edges)
      m << " " << c.non_manifold_edges << " edges shared by more than two faces";
    if (c.non_manifold_edges && c.non_manifold_vertices) m << ",";
    if (c.non_manifold_vertices)
      m << " " << c.non_manifold_vertices << " vertices where separate sheets touch";
    throw MeshError(m.str(), "--repair splits such vertices and edges; check the result");
  }
  if (!c.closed()) {
    m << "mesh is not closed: " << c.boundary_edges << " boundary edges";
    throw MeshError(m.str(), "--repair stitches borders and fills small holes");
  }
  if (c.components > 1) {
    m << "mesh has " << c.components << " separate components";
    throw MeshError(m.str(), "one file should hold one particle; --repair keeps the largest");
  }
  if (!c.oriented()) {
    m << "faces are not consistently oriented: " << c.misoriented_edges
      << " edges traversed the same way by both faces";
    throw MeshError(m.str(), "--repair orients them");
  }
  if (c.degenerate_faces > 0) {
    m << "mesh has " << c.degenerate_faces << " degenerate (zero-area) faces";
    throw MeshError(m.str(), "--repair drops them");
  }
  if (c.flat()) {
    throw MeshError("mesh encloses no volume (it is flat)", "a particle scan must bound a solid");
  }
  if (c.signed_volume_m3 < 0) {
    throw MeshError("mesh is inside out (its faces point inwards: negative volume)",
                    "--repair orients it outward");
  }
}

}  // namespace meshio
