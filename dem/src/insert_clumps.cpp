#include "dem/insert_clumps.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "dem/dem_error.h"

namespace dem {
namespace {

// std::mt19937_64's sequence is fixed by the C++ standard (its distributions are not): the
// same insertion on every machine for a seed.
struct Rng {
  std::mt19937_64 g;
  uint64_t next() { return g(); }
  double uniform() { return static_cast<double>(g() >> 11) * 0x1.0p-53; }
};

// Uniform random rotation (Shoemake 1992), unit up to rounding (normalized where it is used, once:
// a second normalization moves the last bit, and a pour is chaotic enough to show it).
Eigen::Quaterniond random_rotation(Rng& rng) {
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  return Eigen::Quaterniond(
      std::sqrt(u1) * std::cos(2 * M_PI * u3), std::sqrt(1 - u1) * std::sin(2 * M_PI * u2),
      std::sqrt(1 - u1) * std::cos(2 * M_PI * u2), std::sqrt(u1) * std::sin(2 * M_PI * u3));
}

}  // namespace

std::vector<int> insert_clumps(World& world, const clumplib::Library& lib, const InsertSpec& s,
                               std::vector<int>* templates_out) {
  std::vector<const clumplib::TemplateClump*> pool;
  std::vector<int> pool_template;
  for (size_t i = 0; i < lib.templates.size(); ++i)
    if (const auto* c = lib.templates[i].with_spheres(s.spheres_per_clump)) {
      pool.push_back(c);
      pool_template.push_back(static_cast<int>(i));
    }
  if (pool.empty())
    throw DemError(
        "the library has no clumps of " + std::to_string(s.spheres_per_clump) + " spheres",
        "build it with -n " + std::to_string(s.spheres_per_clump));
  if (s.count <= 0 && !(s.mass_kg > 0))
    throw DemError("insert needs a count or a mass", "e.g. \"count\": 200");
  if (!(s.size_scale > 0 && std::isfinite(s.size_scale)))
    throw DemError("the clumps' size scale must be a positive number", "e.g. 3.2");
  if (!((s.region_max_m - s.region_min_m).array() > 0).all())
    throw DemError("the insertion region is empty", "region_max_m must exceed region_min_m");
  Rng rng{std::mt19937_64(s.seed)};
  std::vector<std::pair<Eigen::Vector3d, double>> world_spheres;
  struct Placed {
    Eigen::Vector3d c;
    double r;
  };
  std::vector<Placed> placed;
  if (s.avoid_existing)
    for (size_t b = 0; b < world.bodies().size(); ++b) {
      const Body& B = world.bodies()[b];
      if (!world.body_active(static_cast<int>(b))) continue;
      const double reach = world.bounding_radius_m(static_cast<int>(b));
      const Eigen::Vector3d lo = s.region_min_m.array() - reach,
                            hi = s.region_max_m.array() + reach;
      if ((B.x.array() > lo.array()).all() && (B.x.array() < hi.array()).all())
        placed.push_back({B.x, reach});
    }
  std::vector<int> bodies;
  size_t next_template = 0;
  double mass = 0;
  std::vector<int> given_pool;  // position in pool of each given template
  for (int t : s.templates) {
    const auto it = std::find(pool_template.begin(), pool_template.end(), t);
    if (it == pool_template.end())
      throw DemError("template " + std::to_string(t) + " has no clump of that N", "");
    given_pool.push_back(static_cast<int>(it - pool_template.begin()));
  }
  while (s.count > 0 ? static_cast<int>(bodies.size()) < s.count : mass < s.mass_kg) {
    if (!s.templates.empty() && next_template >= given_pool.size()) break;
    const size_t pick = s.templates.empty() ? rng.next() % pool.size() : given_pool[next_template];
    const clumplib::TemplateClump& tc = *pool[pick];
    const clumplib::MassModel& mm = tc.clump.mass(s.mass_model);
    const double k = s.size_scale;
    double rb = 0;
    for (const auto& sp : tc.clump.spheres)
      rb = std::max(rb, k * ((sp.centre_m - mm.centre_of_mass_m).norm() + sp.radius_m));
    bool ok = false;
    Eigen::Vector3d at;
    Eigen::Quaterniond q;
    for (int a = 0; a < s.max_attempts_per_clump && !ok; ++a) {
      for (int d = 0; d < 3; ++d)
        at[d] = s.region_min_m[d] + rb +
                rng.uniform() * (s.region_max_m[d] - s.region_min_m[d] - 2 * rb);
      ok = ((s.region_max_m - s.region_min_m).array() > 2 * rb).all();
      for (const Placed& p : placed)
        if (ok && (p.c - at).squaredNorm() < (p.r + rb) * (p.r + rb)) ok = false;
      if (ok && s.allowed) {
        q = random_rotation(rng);
        const Eigen::Quaterniond unit = q.normalized();
        world_spheres.clear();
        for (const auto& sp : tc.clump.spheres)
          world_spheres.push_back(
              {at + unit * (k * (sp.centre_m - mm.centre_of_mass_m)), k * sp.radius_m});
        ok = s.allowed(world_spheres);
      }
    }
    if (!ok && s.as_many_as_fit) break;  // the region is full for now
    ++next_template;
    if (!ok) {
      std::ostringstream m;
      m << "could place only " << placed.size() << " clumps in the insertion region";
      throw DemError(
          m.str(),
          "enlarge the region (a loose pour needs about 3 times the bulk volume) or insert fewer");
    }
    if (!s.allowed) q = random_rotation(rng);
    BodySpec b;
    b.spheres = tc.clump.spheres;
    b.mass = mm;
    for (auto& sp : b.spheres) sp.centre_m *= k, sp.radius_m *= k;
    b.mass.centre_of_mass_m *= k;
    b.mass.mass_kg *= s.density_scale * k * k * k;
    b.mass.inertia_kgm2 *= s.density_scale * std::pow(k, 5);
    b.orientation = q.normalized();
    b.velocity_m_s = s.velocity_m_s;
    // Put the centre of mass at `at`.
    b.position_m = at - b.orientation * b.mass.centre_of_mass_m;
    bodies.push_back(world.add_body(b));
    if (templates_out) templates_out->push_back(pool_template[pick]);
    placed.push_back({at, rb});
    mass += b.mass.mass_kg;
  }
  return bodies;
}

}  // namespace dem
