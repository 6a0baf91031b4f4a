#include "dem/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "clumplib/Library.h"
#include "clumplib/library_io.h"
#include "clumplib/sphere_sum_mass.h"
#include "dem/dem_error.h"
#include "dem/insert_clumps.h"
#include "dem/sphere_body.h"

namespace dem {
namespace {

Eigen::Vector3d vec3(const Params& p, const std::string& key, const Eigen::Vector3d& fallback) {
  if (!p.has(key)) return fallback;
  const std::vector<double> v = p.numbers(key);
  if (v.size() != 3) throw DemError(p.where_of(key) + ": needs 3 numbers", "e.g. [0, 0, 1]");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}
Eigen::Vector3d vec3(const Params& p, const std::string& key) {
  if (!p.has(key)) throw DemError(p.where() + ": missing key '" + key + "'", "it is required here");
  return vec3(p, key, Eigen::Vector3d::Zero());
}

void add_quad(Wall& w, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
              const Eigen::Vector3d& d) {
  w.triangles.push_back({a, b, c});
  w.triangles.push_back({a, c, d});
}

Wall read_wall(const Params& p) {
  Wall w;
  const std::string type = p.text("type");
  w.name = p.text("name", "");
  w.friction = p.number("friction", 0.0);
  if (w.friction < 0)
    throw DemError(p.where_of("friction") + ": friction must not be negative", "use 0 to 2");
  w.motion.velocity_m_s = vec3(p, "velocity_m_s", Eigen::Vector3d::Zero());
  w.motion.angular_velocity_rad_s = vec3(p, "angular_velocity_rad_s", Eigen::Vector3d::Zero());
  w.motion.centre_m = vec3(p, "rotation_centre_m", Eigen::Vector3d::Zero());
  w.start_s = p.number("start_s", 0.0);
  w.end_s = p.number("end_s", INFINITY);
  if (!(w.end_s > w.start_s))
    throw DemError(p.where_of("end_s") + ": end_s must be after start_s",
                   "the wall exists from start_s to end_s");
  if (type == "plane") {
    w.kind = Wall::Kind::plane;
    w.point_m = vec3(p, "point_m");
    w.normal = vec3(p, "normal");
  } else if (type == "polygon") {
    w.kind = Wall::Kind::triangles;
    const auto v = p.rows("vertices_m");
    if (v.size() < 3)
      throw DemError(p.where_of("vertices_m") + ": a polygon needs 3 or more vertices", "");
    std::vector<Eigen::Vector3d> pts;
    for (const auto& r : v) {
      if (r.size() != 3)
        throw DemError(p.where_of("vertices_m") + ": each vertex needs 3 numbers", "");
      pts.emplace_back(r[0], r[1], r[2]);
    }
    // Planar, convex and with an area, as the fan of triangles below needs (a bow-tie, a bent
    // or a collinear list was taken as given, and made overlapping or empty triangles).
    Eigen::Vector3d n = Eigen::Vector3d::Zero();  // Newell's normal, |n| = 2 x area
    double size = 0;
    for (size_t k = 0; k < pts.size(); ++k) {
      n += pts[k].cross(pts[(k + 1) % pts.size()]);
      size = std::max(size, (pts[k] - pts[0]).norm());
    }
    if (!(n.norm() > 1e-12 * size * size))
      throw DemError(p.where_of("vertices_m") +
                         ": the polygon has no area (its vertices are on one line, or it crosses "
                         "itself)",
                     "give the corners of a flat convex polygon in order");
    n.normalize();
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& q : pts) centre += q / static_cast<double>(pts.size());
    size_t worst = 0;
    for (size_t k = 1; k < pts.size(); ++k)
      if (std::abs(n.dot(pts[k] - centre)) > std::abs(n.dot(pts[worst] - centre))) worst = k;
    const double off_m = std::abs(n.dot(pts[worst] - centre));
    if (off_m > 1e-9 * size) {
      std::ostringstream m;
      m << p.where_of("vertices_m") << ": the polygon is not flat: vertex " << worst << " is "
        << off_m << " m off its plane";
      throw DemError(m.str(), "a polygon wall is flat; use a mesh wall for a bent surface");
    }
    for (size_t k = 0; k < pts.size(); ++k) {
      const Eigen::Vector3d e0 = pts[(k + 1) % pts.size()] - pts[k],
                            e1 = pts[(k + 2) % pts.size()] - pts[(k + 1) % pts.size()];
      if (n.dot(e0.cross(e1)) < -1e-12 * size * size)
        throw DemError(p.where_of("vertices_m") + ": the polygon is not convex at vertex " +
                           std::to_string((k + 1) % pts.size()),
                       "give the corners of a convex polygon in order, or use a mesh wall");
    }
    for (size_t k = 1; k + 1 < pts.size(); ++k) w.triangles.push_back({pts[0], pts[k], pts[k + 1]});
  } else if (type == "box") {
    // The inner faces of an axis-aligned box, optionally without its top.
    w.kind = Wall::Kind::triangles;
    const Eigen::Vector3d lo = vec3(p, "min_m"), hi = vec3(p, "max_m");
    if (!((hi - lo).array() > 0).all())
      throw DemError(p.where_of("max_m") + ": max_m must exceed min_m", "");
    auto c = [&](int i) {
      return Eigen::Vector3d(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                             i & 4 ? hi.z() : lo.z());
    };
    add_quad(w, c(0), c(1), c(3), c(2));  // floor
    add_quad(w, c(0), c(4), c(5), c(1));  // y = min
    add_quad(w, c(2), c(3), c(7), c(6));  // y = max
    add_quad(w, c(0), c(2), c(6), c(4));  // x = min
    add_quad(w, c(1), c(5), c(7), c(3));  // x = max
    if (!p.flag("open_top", true)) add_quad(w, c(4), c(6), c(7), c(5));
  } else if (type == "cylinder") {
    w.kind = Wall::Kind::cylinder;
    w.point_m = vec3(p, "point_m");
    w.normal = vec3(p, "axis");
    w.radius_m = p.number("radius_m");
    if (!(w.radius_m > 0)) throw DemError(p.where_of("radius_m") + ": radius must be positive", "");
    w.axial_min_m = p.number("axial_min_m", -INFINITY);
    w.axial_max_m = p.number("axial_max_m", INFINITY);
    if (!(w.axial_max_m > w.axial_min_m))
      throw DemError(p.where_of("axial_max_m") + ": axial_max_m must exceed axial_min_m", "");
    w.two_sided = p.flag("two_sided", false);
  } else if (type == "mesh") {
    w.kind = Wall::Kind::triangles;
    for (const auto& t : p.rows("triangles_m")) {
      if (t.size() != 9)
        throw DemError(p.where_of("triangles_m") + ": each triangle needs 9 numbers",
                       "x0 y0 z0 ... z2");
      w.triangles.push_back({Eigen::Vector3d(t[0], t[1], t[2]), Eigen::Vector3d(t[3], t[4], t[5]),
                             Eigen::Vector3d(t[6], t[7], t[8])});
    }
    if (w.triangles.empty())
      throw DemError(p.where_of("triangles_m") + ": a mesh wall needs triangles", "");
  } else {
    throw DemError(p.where_of("type") + ": unknown wall type '" + type + "'",
                   "one of plane, polygon, box, cylinder, mesh");
  }
  if (w.kind != Wall::Kind::triangles && !(w.normal.norm() > 0))
    throw DemError(p.where() + ": a wall's normal or axis must not be zero", "e.g. [0, 0, 1]");
  return w;
}

BodySpec read_body(const Params& p) {
  std::vector<clumplib::Sphere> spheres;
  for (const auto& s : p.rows("spheres_m")) {
    if (s.size() != 4)
      throw DemError(p.where_of("spheres_m") + ": each sphere is [x, y, z, r]", "");
    if (!(s[3] > 0))
      throw DemError(p.where_of("spheres_m") + ": a sphere's radius must be positive", "");
    spheres.push_back({Eigen::Vector3d(s[0], s[1], s[2]), s[3]});
  }
  if (spheres.empty())
    throw DemError(p.where_of("spheres_m") + ": a body needs at least one sphere", "");
  BodySpec b;
  if (p.has("mass_kg")) {
    // Mass properties given explicitly (e.g. a clump's `mesh` model), in the body's own frame.
    b.spheres = spheres;
    b.mass.mass_kg = p.number("mass_kg");
    b.mass.centre_of_mass_m = vec3(p, "centre_of_mass_m", Eigen::Vector3d::Zero());
    const auto I = p.rows("inertia_kgm2");
    if (I.size() != 3 || I[0].size() != 3 || I[1].size() != 3 || I[2].size() != 3)
      throw DemError(p.where_of("inertia_kgm2") + ": needs a 3 x 3 matrix", "");
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) b.mass.inertia_kgm2(i, j) = I[i][j];
    if (!(b.mass.mass_kg > 0))
      throw DemError(p.where_of("mass_kg") + ": mass must be positive", "");
  } else {
    const double rho = p.number("density_kg_m3");
    if (!clumplib::particle_density_in_range(rho))
      throw DemError(p.where_of("density_kg_m3") + ": density must be " +
                         std::string(clumplib::kParticleDensityRange),
                     "check the unit; rock is about 2600");
    b = sphere_body(spheres, rho);
  }
  b.position_m = vec3(p, "position_m", Eigen::Vector3d::Zero());
  b.velocity_m_s = vec3(p, "velocity_m_s", Eigen::Vector3d::Zero());
  b.angular_velocity_rad_s = vec3(p, "angular_velocity_rad_s", Eigen::Vector3d::Zero());
  if (p.has("orientation_wxyz")) {
    const auto q = p.numbers("orientation_wxyz");
    if (q.size() != 4)
      throw DemError(p.where_of("orientation_wxyz") + ": needs 4 numbers", "[w, x, y, z]");
    b.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    if (!(b.orientation.norm() > 0))
      throw DemError(p.where_of("orientation_wxyz") + ": must not be zero", "");
    b.orientation.normalize();
  }
  b.fixed = p.flag("fixed", false);
  return b;
}

// The most steps a scenario may run: far beyond any run's reach (a day at 1e7 steps a second
// is 1e12), and well inside the 64-bit step counts and their arithmetic.
constexpr double kMaxSteps = 1e12;

// A body wholly behind a plane wall, or wholly outside a cylinder, is outside the domain.
void check_inside(const World& w) {
  for (size_t k = 0; k < w.sphere_count(); ++k) {
    const Eigen::Vector3d x = w.sphere_position(k);
    for (size_t wi = 0; wi < w.walls().size(); ++wi) {
      const Wall& wall = w.walls()[wi];
      if (wall.start_s > 0) continue;
      const std::string name = wall.name.empty() ? std::to_string(wi) : "'" + wall.name + "'";
      if (wall.kind == Wall::Kind::plane && (x - wall.point_m).dot(wall.normal) < 0) {
        std::ostringstream m;
        m << "body " << w.sphere_body(k) << " starts behind wall " << name
          << " (outside the domain)";
        throw DemError(m.str(), "place bodies on the side its normal points to");
      }
      if (wall.kind == Wall::Kind::cylinder && !wall.two_sided) {
        const Eigen::Vector3d rel = x - wall.point_m;
        const double s = rel.dot(wall.normal);
        if (s >= wall.axial_min_m && s <= wall.axial_max_m &&
            (rel - s * wall.normal).norm() > wall.radius_m) {
          std::ostringstream m;
          m << "body " << w.sphere_body(k) << " starts outside cylinder " << name;
          throw DemError(m.str(), "place bodies inside its radius");
        }
      }
    }
  }
}

}  // namespace

Scenario build_scenario(const Params& p) {
  Scenario sc;
  WorldSettings s;
  s.time_step_s = p.number("time_step_s", 0.0);
  if (p.has("time_step_s") && !(s.time_step_s > 0))
    throw DemError(p.where_of("time_step_s") + ": time step must be positive", "or leave it out");
  s.safety_factor = p.number("safety_factor", 0.2);
  if (!(s.safety_factor > 0 && s.safety_factor <= 1))
    throw DemError(p.where_of("safety_factor") + ": must be in (0, 1]", "0.2 is usual");
  s.gravity_m_s2 = vec3(p, "gravity_m_s2", Eigen::Vector3d(0, 0, -9.81));
  s.skin_m = p.number("skin_m", 0.0);
  sc.duration_s = p.number("duration_s");
  if (!(sc.duration_s > 0))
    throw DemError(p.where_of("duration_s") + ": duration must be positive", "");
  sc.world = std::make_unique<World>(ContactLaw::from_params(p.dict("contact")), s);
  if (p.has("walls"))
    for (const Params* w : p.dicts("walls")) {
      const Wall wall = read_wall(*w);  // (its errors name their key)
      try {
        sc.world->add_wall(wall);
      } catch (const DemError& e) {
        throw DemError(w->where() + ": " + e.what(), e.hint());  // named by the wall
      }
    }
  if (p.has("bodies"))
    for (const Params* b : p.dicts("bodies")) sc.world->add_body(read_body(*b));
  if (p.has("insert"))
    for (const Params* in : p.dicts("insert")) {
      InsertSpec is;
      const std::string file = in->text("library");
      clumplib::Library lib;
      try {
        lib = clumplib::read_library(file);
      } catch (const clumplib::LibraryError& e) {
        throw DemError(in->where_of("library") + ": " + e.what(),
                       "build it with rockclump library build");
      }
      is.spheres_per_clump = static_cast<int>(in->whole_number("spheres_per_clump", 10, 1, 1000));
      try {
        is.mass_model = clumplib::parse_mass_model(in->text("mass_model", "mesh"));
      } catch (const std::invalid_argument& e) {
        throw DemError(in->where_of("mass_model") + ": " + e.what(), "");
      }
      // (Absent: 0, and then a mass is needed.)
      is.count = static_cast<int>(in->whole_number("count", 0, 1, 100000000, "e.g. 200"));
      is.mass_kg = in->number("mass_kg", 0);
      if (in->has("mass_kg") && !(is.mass_kg > 0))
        throw DemError(in->where_of("mass_kg") + ": must be positive", "e.g. 2.5 (kg)");
      if (in->has("count") && in->has("mass_kg"))
        throw DemError(in->where() + ": give a count or a mass, not both", "e.g. \"count\": 200");
      is.region_min_m = vec3(*in, "region_min_m");
      is.region_max_m = vec3(*in, "region_max_m");
      // (Up to 2^53: a double holds every whole number below it.)
      is.seed = static_cast<uint64_t>(in->whole_number("seed", 1, 0, 9007199254740992LL));
      const double rho = in->number("particle_density_kg_m3", lib.particle_density_kg_m3);
      // (The library's own range: 1e9 kg/m3 was taken.)
      if (!clumplib::particle_density_in_range(rho))
        throw DemError(in->where_of("particle_density_kg_m3") + ": must be " +
                           std::string(clumplib::kParticleDensityRange),
                       "check the unit; rock is about 2600");
      is.density_scale = rho / lib.particle_density_kg_m3;
      try {
        insert_clumps(*sc.world, lib, is);
      } catch (const DemError& e) {
        throw DemError(in->where() + ": " + e.what(), e.hint());
      }
    }
  if (sc.world->bodies().empty())
    throw DemError(p.where() + ": the scenario has no bodies", "add \"bodies\"");
  if (const Params* o = p.dict_or_null("output")) {
    sc.output.interval_s = o->number("interval_s", 1e-3);
    sc.output.vtk_interval_s = o->number("vtk_interval_s", 0.0);
    sc.output.checkpoint_interval_s = o->number("checkpoint_interval_s", 0.0);
    if (!(sc.output.interval_s > 0))
      throw DemError(o->where_of("interval_s") + ": must be positive", "");
    // (A negative interval was taken as none, or as the default, without a word.)
    for (const char* k : {"vtk_interval_s", "checkpoint_interval_s"})
      if (o->has(k) && !(o->number(k) >= 0))
        throw DemError(o->where_of(k) + ": must be positive",
                       "0, or leave it out, for the default");
  }
  if (sc.output.checkpoint_interval_s <= 0) sc.output.checkpoint_interval_s = sc.duration_s / 10;
  p.reject_unused();
  sc.world->prepare();
  // The run counts its steps in 64-bit integers: a duration of 1e30 s (an exponent's typo) made
  // the count overflow, and the run ended at once, with no step and no error; a duration of
  // less than half a step ran no step either.
  const double steps = sc.duration_s / sc.world->dt_s();
  if (!(steps >= 0.5) || !(steps <= kMaxSteps)) {
    std::ostringstream m;
    m << p.where_of("duration_s") << ": " << sc.duration_s << " s is " << steps << " steps of "
      << sc.world->dt_s() << " s, "
      << (steps < 0.5 ? "less than one" : "more than " + std::to_string(int64_t(kMaxSteps)));
    throw DemError(m.str(), "check the duration's unit and exponent");
  }
  check_inside(*sc.world);
  sc.world->start();
  return sc;
}

}  // namespace dem
