// What the virtual lab tests share: the world for a set of properties, containers made of
// walls, pouring, settling, and measuring a packing. Internal to dem.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "clumplib/Library.h"
#include "dem/experiment.h"
#include "dem/properties.h"
#include "dem/world.h"

namespace dem::lab {

// One seed's run of an experiment.
struct Run {
  World world;
  std::vector<int> bodies;              // the clumps poured
  std::vector<int> templates;           // their library template indices
  std::vector<double> union_volume_m3;  // per poured clump (scaled with the mass model's size)
  Run(const Properties& p) : world(p.contact, settings(p)) {}
  static WorldSettings settings(const Properties& p);
};

// The mean volume of the library's clumps (their union volume) at props.spheres_per_clump.
double mean_clump_volume_m3(const clumplib::Library& lib, const Properties& props);

// A clump's bounding radius about its centre of mass (m).
double bounding_radius_m(const clumplib::TemplateClump& tc, clumplib::MassModelKind mass_model);

// Linear scale of the container so that it holds about `particles` clumps when it holds
// `full_count` at full size (1 when particles is 0).
double scale_for(int particles, int full_count);

// An axis-aligned box of plane polygons (two triangles each): floor and four sides (named
// floor, x0, x1, y0, y1), open at the top; the sides reach height_m.
std::vector<int> add_box(World& w, double side_x_m, double side_y_m, double height_m,
                         double friction);
// An infinite plane wall through point_m with the unit normal towards the particles' side;
// returns its index.
int add_plane(World& w, const std::string& name, const Eigen::Vector3d& point_m,
              const Eigen::Vector3d& normal, double friction);
// A square or rectangular polygon in the plane z = z_m.
int add_rectangle(World& w, double x0, double x1, double y0, double y1, double z_m, double friction,
                  const std::string& name);

// What is poured, beyond the library: clumps enlarged (the scaled beds) and where in the region
// they may appear (clear of a tube standing in it).
struct PourShape {
  double size_scale = 1.0;
  // Leave out the templates whose bounding sphere is wider than the region's narrowest side
  // (they could only wait at the back of the line).
  bool skip_misfits = false;
  std::function<bool(const std::vector<std::pair<Eigen::Vector3d, double>>& spheres)> allowed;
  double speed_m_s = 1.0;  // downward, as inserted: poured, not dropped from rest
};

// The order in which a pour takes its clumps: `count` template indices drawn as from shuffled
// decks, each deck holding every one of `templates` once, so that any run of the order holds
// each template nearly equally often and a reduced box carries the library's proportions.
// Drawn independently instead, the 40 clumps of a reduced box, from a library whose sphere-sum
// to union volume ratios run from 1.14 to 2.49, moved its bulk density (mass model
// `uncorrected`) by 7 % from seed to seed; from decks, by 3.4 % (one standard deviation over 32
// seeds, docs/calibration.md). Empty when `templates` is.
std::vector<int> pour_order(const std::vector<int>& templates, int count, uint64_t seed);

// Pours `count` clumps from a region [lo, hi] (seeded), recording their templates and volumes.
// When no more fit for 3 s of pouring, the pour ends if at least `enough` are in (negative: all
// are needed), else throws DemError. With `enough` in and the bed at rest, the rest of the 3 s
// is one search with as many insertion attempts.
void pour(Run& run, const clumplib::Library& lib, const Properties& props, int count,
          const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, uint64_t seed, int enough = -1,
          const PourShape& shape = {});

// The root-mean-square speed of the active clumps' surfaces (|v| + |omega| r_bound), m/s; 0
// when there are none.
double rms_surface_speed_m_s(const Run& run);

// Runs until the clumps' RMS speed is below v_m_s (checked every 0.01 s) or t_max_s more
// seconds have passed. Clumps below z_remove_m are removed on the way (fallen off a platform).
void settle(Run& run, double t_max_s, double v_m_s = 0.01,
            double z_remove_m = -std::numeric_limits<double>::infinity());

// The highest sphere top of the active clumps (m; 0 with none).
double surface_height_m(const World& w);

// Removes the clumps whose centre of mass is above z (levelling the surface).
void strike_off(Run& run, double z_m);

// Solid fraction and bulk density inside an axis-aligned region, by sampling points on a grid
// of n^3: a point in any sphere is solid, and carries the density of its clump (mass / union
// volume).
struct Packing {
  double solid_fraction = 0, bulk_density_kg_m3 = 0;
};
Packing sample_packing(const Run& run, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                       int n = 48);

// Writes a VTK snapshot of the spheres (active clumps only) to out_dir/name.vtk, and of the
// triangle walls present to out_dir/name_walls.vtk, if out_dir is set.
void snapshot(const Run& run, const ExperimentOptions& o, const std::string& name);

double mean(const std::vector<double>& v);
double stdev(const std::vector<double>& v);
// Least-squares slope and intercept of y on x.
std::pair<double, double> line_fit(const std::vector<double>& x, const std::vector<double>& y);

// The box filled level to its rim for the bulk density test (shared with repose); returns its
// side length, m.
double fill_box(Run& run, const clumplib::Library& lib, const Properties& props,
                const ExperimentOptions& o, uint64_t seed);
// The bulk density test's results for the box of side L filled by fill_box: scalars and the
// density profile curve, named with `prefix` in front, added to r. Returns the clumps in the box.
int measure_fill(const Run& run, double L, const std::string& prefix, ExperimentResult& r);

// The experiments, one seed each.
ExperimentResult fill(const clumplib::Library&, const Properties&, const ExperimentOptions&,
                      uint64_t seed);
ExperimentResult repose(const clumplib::Library&, const Properties&, const ExperimentOptions&,
                        uint64_t seed);
ExperimentResult compression(const clumplib::Library&, const Properties&, const ExperimentOptions&,
                             uint64_t seed);
ExperimentResult wall_friction(const clumplib::Library&, const Properties&,
                               const ExperimentOptions&, uint64_t seed);
ExperimentResult hopper(const clumplib::Library&, const Properties&, const ExperimentOptions&,
                        uint64_t seed);
ExperimentResult roll_off(const clumplib::Library&, const Properties&, const ExperimentOptions&,
                          uint64_t seed);
ExperimentResult platen(const clumplib::Library&, const Properties&, const ExperimentOptions&,
                        uint64_t seed);
ExperimentResult tunnel(const clumplib::Library&, const Properties&, const ExperimentOptions&,
                        uint64_t seed);
// Checks the compression's settings (lever_ratio); throws DemError naming the setting.
void check_compression_settings(const Params& settings);
// Reads and checks the tunnel's settings (bed, method, axis, diameter_mm, steps); throws
// DemError naming the setting.
void check_tunnel_settings(const Params& settings);

}  // namespace dem::lab
