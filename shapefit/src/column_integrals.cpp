#include "shapefit/column_integrals.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace shapefit {
namespace {

struct Crossing {
  int col;
  double w;
  int enter;  // +1 entering the mesh going up the column, -1 leaving
};
struct Chord {
  int col;
  double a, b;
};

// The part of one row's sums a column adds.
struct RowSums {
  double union_v = 0, mesh_v = 0, common_v = 0;
  double fu = 0, fv = 0, fw = 0;                                // first moments, (u, v, w) frame
  double suu = 0, svv = 0, sww = 0, suv = 0, suw = 0, svw = 0;  // second moments
};

// Length of the overlap of two sorted lists of disjoint intervals.
double overlap(const std::vector<std::array<double, 2>>& x,
               const std::vector<std::array<double, 2>>& y) {
  double s = 0;
  size_t i = 0, j = 0;
  while (i < x.size() && j < y.size()) {
    const double lo = std::max(x[i][0], y[j][0]), hi = std::min(x[i][1], y[j][1]);
    if (hi > lo) s += hi - lo;
    if (x[i][1] < y[j][1])
      ++i;
    else
      ++j;
  }
  return s;
}

}  // namespace

ColumnIntegrals column_integrals(const std::vector<clumplib::Sphere>& spheres,
                                 const meshio::Mesh& mesh, double h) {
  if (!(h > 0) || !std::isfinite(h))
    throw std::invalid_argument("the column spacing must be positive");
  ColumnIntegrals out;
  out.spacing_m = h;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const auto& s : spheres) {
    lo = lo.cwiseMin(s.centre_m - Eigen::Vector3d::Constant(s.radius_m));
    hi = hi.cwiseMax(s.centre_m + Eigen::Vector3d::Constant(s.radius_m));
  }
  if (mesh.V.rows() > 0) {
    lo = lo.cwiseMin(mesh.V.colwise().minCoeff().transpose());
    hi = hi.cwiseMax(mesh.V.colwise().maxCoeff().transpose());
  }
  if (!(lo.array() <= hi.array()).all()) return out;
  // Columns along w, the longest extent; (u, v, w) is a cyclic permutation of (x, y, z), so it is
  // right-handed and a triangle's projected orientation is the sign of its normal's w component.
  int w = 0;
  (hi - lo).maxCoeff(&w);
  const int u = (w + 1) % 3, v = (w + 2) % 3;
  // The grid is shifted by an irrational fraction of a cell so columns do not line up with the
  // axis-aligned edges and vertices that built meshes have.
  const double shift = 0.3819660112501051 * h;
  const double u0 = lo[u] - shift, v0 = lo[v] - shift;
  const int nu = static_cast<int>(std::ceil((hi[u] - u0) / h)) + 1;
  const int nv = static_cast<int>(std::ceil((hi[v] - v0) / h)) + 1;
  auto centre_u = [&](int i) { return u0 + (i + 0.5) * h; };
  auto centre_v = [&](int j) { return v0 + (j + 0.5) * h; };
  // First column index whose centre is >= x (along u or v).
  auto first_at_or_after = [&](double x, double origin) {
    return static_cast<int>(std::ceil((x - origin) / h - 0.5));
  };

  // A mesh the wrong way out would give negative windings: orient by the signed volume.
  double signed_volume = 0;
  for (int f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    signed_volume += a.dot(b.cross(c)) / 6;
  }
  const int orientation = signed_volume < 0 ? -1 : 1;

  // Bucket triangles and spheres by the rows they may touch (a superset; the exact tests follow).
  std::vector<std::vector<int>> tri_rows(nv), sph_rows(nv);
  auto bucket = [&](std::vector<std::vector<int>>& rows, double a, double b, int id) {
    const int j0 = std::max(0, first_at_or_after(a, v0) - 1);
    const int j1 = std::min(nv - 1, first_at_or_after(b, v0) + 1);
    for (int j = j0; j <= j1; ++j) rows[j].push_back(id);
  };
  for (int f = 0; f < mesh.F.rows(); ++f) {
    double a = INFINITY, b = -INFINITY;
    for (int k = 0; k < 3; ++k) {
      a = std::min(a, mesh.V(mesh.F(f, k), v));
      b = std::max(b, mesh.V(mesh.F(f, k), v));
    }
    bucket(tri_rows, a, b, f);
  }
  for (size_t s = 0; s < spheres.size(); ++s)
    bucket(sph_rows, spheres[s].centre_m[v] - spheres[s].radius_m,
           spheres[s].centre_m[v] + spheres[s].radius_m, static_cast<int>(s));

  std::vector<RowSums> rows(nv);
  tbb::parallel_for(0, nv, [&](int j) {
    const double vj = centre_v(j);
    std::vector<Crossing> cross;
    for (int f : tri_rows[j]) {
      std::array<Eigen::Vector3d, 3> p;
      for (int k = 0; k < 3; ++k) p[k] = mesh.V.row(mesh.F(f, k)).transpose();
      const double area2 =
          (p[1][u] - p[0][u]) * (p[2][v] - p[0][v]) - (p[1][v] - p[0][v]) * (p[2][u] - p[0][u]);
      if (area2 == 0) continue;
      // Where the row's line meets the triangle's edges. Each edge is taken from its lower end
      // (by v, then u) whichever triangle it belongs to, so both neighbours compute the same
      // point bit for bit; an edge owns the rows in [v_low, v_high).
      double eu[2], ew[2];
      int found = 0;
      for (int k = 0; k < 3 && found < 2; ++k) {
        const Eigen::Vector3d* a = &p[k];
        const Eigen::Vector3d* b = &p[(k + 1) % 3];
        if ((*b)[v] < (*a)[v] || ((*b)[v] == (*a)[v] && (*b)[u] < (*a)[u])) std::swap(a, b);
        if (!((*a)[v] <= vj && vj < (*b)[v])) continue;
        const double t = (vj - (*a)[v]) / ((*b)[v] - (*a)[v]);
        eu[found] = (*a)[u] + t * ((*b)[u] - (*a)[u]);
        ew[found] = (*a)[w] + t * ((*b)[w] - (*a)[w]);
        ++found;
      }
      if (found != 2) continue;
      if (eu[1] < eu[0]) std::swap(eu[0], eu[1]), std::swap(ew[0], ew[1]);
      const int enter = (area2 > 0 ? -1 : 1) * orientation;  // normal up: leaving going up
      for (int i = std::max(0, first_at_or_after(eu[0], u0)); i < nu; ++i) {
        const double ui = centre_u(i);
        if (!(ui < eu[1])) break;
        const double t = eu[1] > eu[0] ? (ui - eu[0]) / (eu[1] - eu[0]) : 0;
        cross.push_back({i, ew[0] + t * (ew[1] - ew[0]), enter});
      }
    }
    std::vector<Chord> chords;
    for (int s : sph_rows[j]) {
      const clumplib::Sphere& sp = spheres[s];
      const double q = sp.radius_m * sp.radius_m - (vj - sp.centre_m[v]) * (vj - sp.centre_m[v]);
      if (!(q > 0)) continue;
      const double half_u = std::sqrt(q);
      for (int i = std::max(0, first_at_or_after(sp.centre_m[u] - half_u, u0)); i < nu; ++i) {
        const double du = centre_u(i) - sp.centre_m[u];
        if (du >= half_u) break;
        const double half_w = std::sqrt(std::max(0.0, q - du * du));
        if (half_w > 0) chords.push_back({i, sp.centre_m[w] - half_w, sp.centre_m[w] + half_w});
      }
    }
    std::sort(cross.begin(), cross.end(), [](const Crossing& a, const Crossing& b) {
      return a.col != b.col ? a.col < b.col : (a.w != b.w ? a.w < b.w : a.enter > b.enter);
    });
    std::sort(chords.begin(), chords.end(), [](const Chord& a, const Chord& b) {
      return a.col != b.col ? a.col < b.col : a.a < b.a;
    });

    RowSums& r = rows[j];
    const double area = h * h;
    std::vector<std::array<double, 2>> in_mesh, in_union;
    size_t ci = 0, si = 0;
    while (ci < cross.size() || si < chords.size()) {
      const int col = std::min(ci < cross.size() ? cross[ci].col : nu,
                               si < chords.size() ? chords[si].col : nu);
      in_mesh.clear();
      in_union.clear();
      int winding = 0;
      double start = 0;
      for (; ci < cross.size() && cross[ci].col == col; ++ci) {
        const int before = winding;
        winding += cross[ci].enter;
        if (before <= 0 && winding > 0) start = cross[ci].w;
        if (before > 0 && winding <= 0) in_mesh.push_back({start, cross[ci].w});
      }
      for (; si < chords.size() && chords[si].col == col; ++si) {
        if (!in_union.empty() && chords[si].a <= in_union.back()[1])
          in_union.back()[1] = std::max(in_union.back()[1], chords[si].b);
        else
          in_union.push_back({chords[si].a, chords[si].b});
      }
      const double uc = centre_u(col);
      for (const auto& m : in_mesh) r.mesh_v += area * (m[1] - m[0]);
      r.common_v += area * overlap(in_mesh, in_union);
      for (const auto& c : in_union) {
        const double len = c[1] - c[0];
        const double iw = 0.5 * (c[1] * c[1] - c[0] * c[0]);
        const double iww = (c[1] * c[1] * c[1] - c[0] * c[0] * c[0]) / 3;
        r.union_v += area * len;
        r.fu += area * len * uc;
        r.fv += area * len * vj;
        r.fw += area * iw;
        // The column is a prism h x h across: its second moments across include h^2 / 12.
        r.suu += area * len * (uc * uc + h * h / 12);
        r.svv += area * len * (vj * vj + h * h / 12);
        r.sww += area * iww;
        r.suv += area * len * uc * vj;
        r.suw += area * uc * iw;
        r.svw += area * vj * iw;
      }
    }
  });

  RowSums t;
  for (const RowSums& r : rows) {
    t.union_v += r.union_v, t.mesh_v += r.mesh_v, t.common_v += r.common_v;
    t.fu += r.fu, t.fv += r.fv, t.fw += r.fw;
    t.suu += r.suu, t.svv += r.svv, t.sww += r.sww;
    t.suv += r.suv, t.suw += r.suw, t.svw += r.svw;
  }
  out.union_volume_m3 = t.union_v;
  out.mesh_volume_m3 = t.mesh_v;
  out.missing_m3 = std::max(0.0, t.mesh_v - t.common_v);
  out.excess_m3 = std::max(0.0, t.union_v - t.common_v);
  out.union_first_m4[u] = t.fu, out.union_first_m4[v] = t.fv, out.union_first_m4[w] = t.fw;
  Eigen::Matrix3d& S = out.union_second_m5;
  S(u, u) = t.suu, S(v, v) = t.svv, S(w, w) = t.sww;
  S(u, v) = S(v, u) = t.suv;
  S(u, w) = S(w, u) = t.suw;
  S(v, w) = S(w, v) = t.svw;
  return out;
}

}  // namespace shapefit
