#include "lab.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>
#include <unordered_map>

#include "../vtk_snapshot.h"
#include "dem/dem_error.h"
#include "dem/insert_clumps.h"

namespace dem::lab {

WorldSettings Run::settings(const Properties& p) {
  WorldSettings s;
  s.safety_factor = p.time_step_safety;
  return s;
}

double mean_clump_volume_m3(const clumplib::Library& lib, const Properties& props) {
  double v = 0;
  int n = 0;
  for (const auto& t : lib.templates)
    if (const auto* c = t.with_spheres(props.spheres_per_clump))
      v += c->clump.metrics.union_volume_m3, ++n;
  if (n == 0)
    throw DemError(
        "the library has no clumps of " + std::to_string(props.spheres_per_clump) + " spheres",
        "build it with -n " + std::to_string(props.spheres_per_clump) +
            " or set spheres_per_clump");
  return v / n;
}

double bounding_radius_m(const clumplib::TemplateClump& tc, clumplib::MassModelKind m) {
  const Eigen::Vector3d c = tc.clump.mass(m).centre_of_mass_m;
  double rb = 0;
  for (const auto& sp : tc.clump.spheres) rb = std::max(rb, (sp.centre_m - c).norm() + sp.radius_m);
  return rb;
}

double scale_for(int particles, int full_count) {
  if (particles <= 0) return 1.0;
  return std::cbrt(static_cast<double>(particles) / full_count);
}

int add_plane(World& w, const std::string& name, const Eigen::Vector3d& point_m,
              const Eigen::Vector3d& normal, double friction) {
  Wall p;
  p.kind = Wall::Kind::plane;
  p.name = name;
  p.point_m = point_m;
  p.normal = normal;
  p.friction = friction;
  return w.add_wall(p);
}

int add_rectangle(World& w, double x0, double x1, double y0, double y1, double z, double friction,
                  const std::string& name) {
  Wall r;
  r.kind = Wall::Kind::triangles;
  r.name = name;
  r.friction = friction;
  const Eigen::Vector3d a(x0, y0, z), b(x1, y0, z), c(x1, y1, z), d(x0, y1, z);
  r.triangles = {{a, b, c}, {a, c, d}};
  return w.add_wall(r);
}

std::vector<int> add_box(World& w, double sx, double sy, double h, double friction) {
  std::vector<int> ids;
  ids.push_back(add_rectangle(w, 0, sx, 0, sy, 0, friction, "floor"));
  auto side = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                  const Eigen::Vector3d& d, const std::string& name) {
    Wall r;
    r.kind = Wall::Kind::triangles;
    r.name = name;
    r.friction = friction;
    r.triangles = {{a, b, c}, {a, c, d}};
    ids.push_back(w.add_wall(r));
  };
  side({0, 0, 0}, {0, sy, 0}, {0, sy, h}, {0, 0, h}, "x0");
  side({sx, 0, 0}, {sx, sy, 0}, {sx, sy, h}, {sx, 0, h}, "x1");
  side({0, 0, 0}, {sx, 0, 0}, {sx, 0, h}, {0, 0, h}, "y0");
  side({0, sy, 0}, {sx, sy, 0}, {sx, sy, h}, {0, sy, h}, "y1");
  return ids;
}

std::vector<int> pour_order(const std::vector<int>& templates, int count, uint64_t seed) {
  if (templates.empty()) return {};
  std::mt19937_64 rng(seed);
  std::vector<int> order(static_cast<size_t>(std::max(0, count))), deck = templates;
  for (size_t i = 0; i < order.size(); ++i) {
    const size_t k = i % deck.size();
    if (k == 0)  // Fisher-Yates, spelled out so that the order is the same on every platform
      for (size_t j = deck.size() - 1; j > 0; --j) std::swap(deck[j], deck[rng() % (j + 1)]);
    order[i] = deck[k];
  }
  return order;
}

void pour(Run& run, const clumplib::Library& lib, const Properties& props, int count,
          const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, uint64_t seed, int enough,
          const PourShape& shape) {
  // As from a hopper: the templates are drawn once (so the size distribution is the library's,
  // whatever fits when), and every 0.05 s the region above the container takes as many more of
  // them as it has room for.
  std::vector<int> candidates;
  const double narrowest = (hi - lo).minCoeff();
  for (size_t i = 0; i < lib.templates.size(); ++i)
    if (const auto* c = lib.templates[i].with_spheres(props.spheres_per_clump)) {
      if (shape.skip_misfits &&
          2 * shape.size_scale * bounding_radius_m(*c, props.mass_model) >= narrowest)
        continue;
      candidates.push_back(static_cast<int>(i));
    }
  mean_clump_volume_m3(lib, props);  // the error when there are none
  if (candidates.empty())
    throw DemError("no clump of the library fits the pouring region",
                   "use a larger container (fewer --particles cuts it)");
  std::vector<int> order = pour_order(candidates, count, seed);
  InsertSpec s;
  s.spheres_per_clump = props.spheres_per_clump;
  s.mass_model = props.mass_model;
  s.region_min_m = lo;
  s.region_max_m = hi;
  s.density_scale = props.particle_density_kg_m3 / lib.particle_density_kg_m3;
  s.as_many_as_fit = true;
  s.avoid_existing = true;
  s.max_attempts_per_clump = 200;
  s.size_scale = shape.size_scale;
  s.allowed = shape.allowed;
  const double volume_scale = std::pow(shape.size_scale, 3);
  s.velocity_m_s = Eigen::Vector3d(0, 0, -shape.speed_m_s);
  auto record = [&](const std::vector<int>& b, const std::vector<int>& tmpl) {
    for (size_t i = 0; i < b.size(); ++i) {
      run.bodies.push_back(b[i]);
      run.templates.push_back(tmpl[i]);
      run.union_volume_m3.push_back(lib.templates[tmpl[i]]
                                        .with_spheres(props.spheres_per_clump)
                                        ->clump.metrics.union_volume_m3 *
                                    volume_scale);
    }
  };
  size_t done = 0;
  double last_progress = run.world.time_s();
  for (int wave = 0; done < order.size(); ++wave) {
    s.templates.assign(order.begin() + done, order.end());
    s.count = static_cast<int>(s.templates.size());
    s.seed = seed * 1000003 + wave;
    std::vector<int> tmpl;
    const std::vector<int> b = insert_clumps(run.world, lib, s, &tmpl);
    record(b, tmpl);
    done += b.size();
    if (!b.empty()) last_progress = run.world.time_s();
    // The next clump in line found no room (in a small container the largest rock may not fit
    // the region at any orientation): it waits at the back of the line, so the others pour.
    if (b.empty() && done + 1 < order.size())
      std::rotate(order.begin() + static_cast<long>(done),
                  order.begin() + static_cast<long>(done) + 1, order.end());
    if (done >= order.size()) break;
    // Full: a container scaled down to a few dozen clumps, a few clump sizes across, packs
    // looser than the pour's headroom allows for. Enough for the test is enough, after three
    // seconds without room: the bed settles and makes room, and every 0.05 s the clump at the
    // front of the line tries again (200 attempts, then it goes to the back). Once the bed is at
    // rest its room no longer changes, so the rest of that wait is one search: each clump still
    // in line gets its share of the attempts the remaining waves would have made.
    const bool have_enough = enough >= 0 && done >= static_cast<size_t>(enough);
    const double waited = run.world.time_s() - last_progress;
    if (have_enough && waited > 0.5 && waited < 3.0 && rms_surface_speed_m_s(run) < 0.02) {
      const size_t left = order.size() - done;
      InsertSpec one = s;
      one.count = 1;
      one.max_attempts_per_clump =
          std::max(s.max_attempts_per_clump,
                   static_cast<int>((3.0 - waited) / 0.05 * s.max_attempts_per_clump / left));
      bool placed = false;
      for (size_t k = 0; k < left && !placed; ++k) {
        one.templates = {order[done + k]};
        one.seed = seed * 1000003 + wave + 7919 * (k + 1);
        std::vector<int> tmpl;
        const std::vector<int> b = insert_clumps(run.world, lib, one, &tmpl);
        if (b.empty()) continue;
        record(b, tmpl);
        std::swap(order[done], order[done + k]);
        ++done;
        placed = true;
      }
      if (!placed) break;
      last_progress = run.world.time_s();
      if (done >= order.size()) break;
      run.world.run_until(run.world.time_s() + 0.05);
      continue;
    }
    if (waited > 3.0) {
      if (have_enough) break;
      // Say how far the pour got and how large the clumps are beside the region: a container
      // scaled to a handful of clumps (--particles 3) can be narrower than its largest rocks.
      double largest_m = 0;
      for (int i : candidates)
        largest_m =
            std::max(largest_m,
                     2 * shape.size_scale *
                         bounding_radius_m(*lib.templates[i].with_spheres(props.spheres_per_clump),
                                           props.mass_model));
      std::ostringstream m;
      m.precision(3);
      m << "no room to pour more clumps: " << done << " of the "
        << (enough >= 0 ? static_cast<size_t>(enough) : order.size())
        << " needed are in after 3 s of pouring (the pouring region is " << 1000 * narrowest
        << " mm across, the largest clump " << 1000 * largest_m << " mm)";
      throw DemError(m.str(),
                     "a container scaled to a few clumps can be too small for them: raise "
                     "--particles, or use a larger container");
    }
    run.world.run_until(run.world.time_s() + 0.05);
  }
}

double rms_surface_speed_m_s(const Run& run) {
  const World& w = run.world;
  double sum = 0;
  int n = 0;
  for (int b : run.bodies) {
    if (!w.body_active(b)) continue;
    const Body& B = w.bodies()[b];
    const double v = B.v.norm() + w.body_omega(b).norm() * w.bounding_radius_m(b);
    sum += v * v, ++n;
  }
  return n ? std::sqrt(sum / n) : 0.0;
}

void settle(Run& run, double t_max_s, double v_m_s, double z_remove_m) {
  World& w = run.world;
  // Targets advance by themselves: run_until stops within half a step of its target, so a loop
  // on time_s() < t_end could wait forever for the last half step.
  const double t_start = w.time_s();
  for (int k = 1; t_start + 0.01 * (k - 1) < t_start + t_max_s; ++k) {
    w.run_until(std::min(t_start + t_max_s, t_start + 0.01 * k));
    // Settled when the root-mean-square speed of the clumps' surfaces is below v: one clump
    // rocking in a gap must not keep a whole bed waiting.
    for (int b : run.bodies)
      if (w.body_active(b) && w.bodies()[b].x.z() < z_remove_m) w.remove_body(b);
    if (rms_surface_speed_m_s(run) < v_m_s) return;
  }
}

double surface_height_m(const World& w) {
  double top = 0;
  for (size_t k = 0; k < w.sphere_count(); ++k)
    if (w.body_active(w.sphere_body(k)))
      top = std::max(top, w.sphere_position(k).z() + w.sphere_radius(k));
  return top;
}

void strike_off(Run& run, double z_m) {
  for (int b : run.bodies)
    if (run.world.body_active(b) && run.world.bodies()[b].x.z() > z_m) run.world.remove_body(b);
}

Packing sample_packing(const Run& run, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                       int n) {
  const World& w = run.world;
  // Density of each poured clump: its mass over its union volume.
  std::unordered_map<int, double> density;
  for (size_t i = 0; i < run.bodies.size(); ++i)
    density[run.bodies[i]] = w.bodies()[run.bodies[i]].mass_kg / run.union_volume_m3[i];
  double rmax = 0;
  for (size_t k = 0; k < w.sphere_count(); ++k) rmax = std::max(rmax, w.sphere_radius(k));
  // Cells of at least a sphere's diameter, and no more than 64 across the region's longest
  // side (tiny spheres in a large region: larger cells, the same answer).
  const double cell = std::max({2 * rmax, (hi - lo).maxCoeff() / 64, 1e-9});
  // A sphere holding a point has its centre within rmax of it, so in one of the (at most) two
  // cells per axis that [p - rmax, p + rmax] spans: a dense block of cells over the region grown
  // by rmax is all the lookup needs, each cell's spheres in index order.
  auto cell_of = [&](double x) { return static_cast<int64_t>(std::floor(x / cell)); };
  const Eigen::Vector3d grown = Eigen::Vector3d::Constant(rmax);
  const Eigen::Vector3d glo = lo - grown, ghi = hi + grown;
  const int64_t x0 = cell_of(glo.x()), y0 = cell_of(glo.y()), z0 = cell_of(glo.z());
  const int64_t nx = cell_of(ghi.x()) - x0 + 1, ny = cell_of(ghi.y()) - y0 + 1,
                nz = cell_of(ghi.z()) - z0 + 1;
  if (!(nx > 0 && ny > 0 && nz > 0)) return {};  // (an empty region holds nothing)
  std::vector<std::vector<int>> grid(static_cast<size_t>(nx * ny * nz));
  auto index = [&](int64_t x, int64_t y, int64_t z) {
    return static_cast<size_t>(((x - x0) * ny + (y - y0)) * nz + (z - z0));
  };
  for (size_t k = 0; k < w.sphere_count(); ++k) {
    if (!w.body_active(w.sphere_body(k)) || !density.count(w.sphere_body(k))) continue;
    const Eigen::Vector3d& c = w.sphere_position(k);
    const int64_t x = cell_of(c.x()), y = cell_of(c.y()), z = cell_of(c.z());
    if (x < x0 || y < y0 || z < z0 || x >= x0 + nx || y >= y0 + ny || z >= z0 + nz) continue;
    grid[index(x, y, z)].push_back(static_cast<int>(k));
  }
  int64_t solid = 0;
  double mass = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < n; ++l) {
        const Eigen::Vector3d p = lo + Eigen::Vector3d((i + 0.5) / n * (hi.x() - lo.x()),
                                                       (j + 0.5) / n * (hi.y() - lo.y()),
                                                       (l + 0.5) / n * (hi.z() - lo.z()));
        const Eigen::Vector3d a = p - grown, b = p + grown;
        const int64_t xa = cell_of(a.x()), xb = cell_of(b.x()), ya = cell_of(a.y()),
                      yb = cell_of(b.y()), za = cell_of(a.z()), zb = cell_of(b.z());
        int found = -1;
        for (int64_t x = xa; x <= xb && found < 0; ++x)
          for (int64_t y = ya; y <= yb && found < 0; ++y)
            for (int64_t z = za; z <= zb && found < 0; ++z)
              for (int k : grid[index(x, y, z)])
                if ((w.sphere_position(k) - p).squaredNorm() <
                    w.sphere_radius(k) * w.sphere_radius(k)) {
                  found = k;
                  break;
                }
        if (found < 0) continue;
        ++solid;
        mass += density.at(w.sphere_body(found));
      }
  const double total = static_cast<double>(n) * n * n;
  return {solid / total, mass / total};
}

void snapshot(const Run& run, const ExperimentOptions& o, const std::string& name) {
  if (o.out_dir.empty()) return;
  std::filesystem::create_directories(o.out_dir);
  write_vtk((std::filesystem::path(o.out_dir) / (name + ".vtk")).string(), run.world, name, true);
  write_walls_vtk((std::filesystem::path(o.out_dir) / (name + "_walls.vtk")).string(), run.world,
                  name);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / v.size();
}

double stdev(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

std::pair<double, double> line_fit(const std::vector<double>& x, const std::vector<double>& y) {
  const double mx = mean(x), my = mean(y);
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < x.size(); ++i)
    sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  const double slope = sxx > 0 ? sxy / sxx : NAN;
  return {slope, my - slope * mx};
}

}  // namespace dem::lab
