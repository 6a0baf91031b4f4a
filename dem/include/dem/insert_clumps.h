// Insert clumps from a library into a region: seeded random positions (no two bounding spheres
// overlapping, none crossing the region's sides) and random orientations, by count or by mass.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "clumplib/Library.h"
#include "dem/world.h"

namespace dem {

struct InsertSpec {
  int spheres_per_clump = 10;
  clumplib::MassModelKind mass_model = clumplib::MassModelKind::mesh;
  int count = 0;       // clumps to insert, or
  double mass_kg = 0;  // total mass to insert (used when count is 0)
  Eigen::Vector3d region_min_m = Eigen::Vector3d::Zero(), region_max_m = Eigen::Vector3d::Zero();
  uint64_t seed = 1;
  double density_scale = 1.0;  // particle density / the library's (calibration varies it)
  // Every clump enlarged by this factor about its centre of mass (the study's scaled beds,
  // x 3.2): mass x s^3, inertia x s^5.
  double size_scale = 1.0;
  // When set, a placement (position and orientation, drawn together) is taken only if allowed
  // says yes to the clump's spheres in the world (centre, radius), e.g. all clear of a tube
  // standing in the region; otherwise anywhere in the region.
  std::function<bool(const std::vector<std::pair<Eigen::Vector3d, double>>& spheres)> allowed;
  int max_attempts_per_clump = 2000;
  // For pouring in waves: stop quietly at the first clump that finds no room, keep clear of the
  // bodies already in the region, and take the templates in this order (indices into
  // lib.templates) instead of drawing them.
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  // of every inserted clump
  bool as_many_as_fit = false;
  bool avoid_existing = false;
  std::vector<int> templates;
};

// Templates are drawn in proportion to their class fractions (each template equally likely, as
// the library's fractions are counts of its templates). Returns the bodies added. Throws DemError
// when the library has no clump of that N, or the region is too full to place them.
// templates_out, when given, receives each inserted clump's index in lib.templates.
std::vector<int> insert_clumps(World& world, const clumplib::Library& lib, const InsertSpec& spec,
                               std::vector<int>* templates_out = nullptr);

}  // namespace dem
