// Shared by the exporters: the per-template data every engine needs, number formatting and the
// example box. Internal to clumplib.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include "clumplib/centred_body.h"
#include "clumplib/export_library.h"

namespace clumplib {
namespace detail {

struct ExportTemplate {
  const Template* source = nullptr;
  std::string id;  // safe for file names and identifiers: [A-Za-z0-9_]
  CentredBody body;
  double volume_m3 = 0;          // mass / particle density: what the engine's density implies
  double bounding_radius_m = 0;  // of the spheres about the centre of mass
  double min_radius_m = 0, max_radius_m = 0;
};

// Per-sphere masses matching the template's mass and centre of mass (point_masses), or, for a
// centre of mass at most kCentreOfMassShiftFraction of the bounding radius outside the hull of
// the sphere centres, the hull's nearest point; an ExportError naming the template where none can.
constexpr double kCentreOfMassShiftFraction = 1e-3;
std::vector<double> centred_point_masses(const ExportTemplate& t);

// One entry per library template with the requested N, in library order.
std::vector<ExportTemplate> export_templates(const Library& lib, const ExportOptions& opt);

// Shortest text that reads back to the same double.
std::string num(double x);

// The example container: a square box of side box_m, open-topped height height_m, holding
// pour_count clumps poured loosely; the critical time step estimate and a neighbour skin.
struct ExampleBox {
  double side_m = 0, height_m = 0;
  double time_step_s = 0;
  double skin_m = 0;
  double mean_mass_kg = 0;
  double dashpot_N_s_m = 0, shear_dashpot_N_s_m = 0;  // for the mean clump pair
};
ExampleBox example_box(const std::vector<ExportTemplate>& ts, const ExportOptions& opt);

// Normal restitution coefficient of the linear spring-dashpot with critical damping ratio beta
// (no tension clamp): e = exp(-pi beta / sqrt(1 - beta^2)).
double restitution_from_damping_ratio(double beta);

// A comment block naming the library, N, the mass model and the class fractions.
std::string header_comment(const Library& lib, const ExportOptions& opt,
                           const std::vector<ExportTemplate>& ts, const std::string& prefix);

// The first n primes above 10000 from start (LIGGGHTS wants prime seeds > 10000).
std::vector<long> primes_from(long start, int n);

std::vector<ExportedFile> export_liggghts(const Library& lib, const ExportOptions& opt,
                                          const std::vector<ExportTemplate>& ts);
std::vector<ExportedFile> export_lammps(const Library& lib, const ExportOptions& opt,
                                        const std::vector<ExportTemplate>& ts);
std::vector<ExportedFile> export_yade(const Library& lib, const ExportOptions& opt,
                                      const std::vector<ExportTemplate>& ts);
std::vector<ExportedFile> export_pfc3d(const Library& lib, const ExportOptions& opt,
                                       const std::vector<ExportTemplate>& ts);
std::vector<ExportedFile> export_vtk(const Library& lib, const ExportOptions& opt,
                                     const std::vector<ExportTemplate>& ts);

}  // namespace detail
}  // namespace clumplib
