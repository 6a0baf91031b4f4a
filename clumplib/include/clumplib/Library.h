// A clump library: templates fitted from scans, at one particle density, with the per-class
// statistics of the reference's Table 1. Plain values, SI units.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "clumplib/Clump.h"

namespace clumplib {

constexpr int kLibraryVersion = 1;

// A particle density outside 100..30000 kg/m3 (pumice to osmium's 22590) is a unit's mistake
// (g/cm3, say): the library file refuses it, and so does every command that writes one.
constexpr double kMinParticleDensity_kg_m3 = 100, kMaxParticleDensity_kg_m3 = 30000;
// The range in words, for the messages that refuse a density outside it.
constexpr const char* kParticleDensityRange = "100 to 30000 kg/m3";
// Inputs: a particle density (kg/m3). Output: whether it is in that range (false for NaN).
constexpr bool particle_density_in_range(double rho_kg_m3) {
  return rho_kg_m3 >= kMinParticleDensity_kg_m3 && rho_kg_m3 <= kMaxParticleDensity_kg_m3;
}

struct TemplateClump {
  int spheres = 0;  // N requested
  Clump clump;      // body frame
  double seconds = 0;
};

struct Template {
  std::string name;          // file stem
  std::string source;        // the scan's path as given
  std::string content_hash;  // "fnv1a64:..." of the scan file's bytes
  std::string unit;          // of the scan file
  std::string shape_class;   // equant, long, flat, intermediate
  double equivalent_diameter_m = 0;
  double mesh_volume_m3 = 0;
  double elongation = 0, flatness = 0, sphericity = 0, convexity = 0;
  std::vector<TemplateClump> clumps;  // one per requested N, ascending
  const TemplateClump* with_spheres(int n) const;
};

// Per class (Table 1): % of the sample and the equivalent radius range and mean.
struct ClassStatistics {
  int count = 0;
  double fraction = 0;
  double rmin_m = 0, rmax_m = 0, rave_m = 0;
};

struct FitSettings {
  std::vector<int> spheres;
  std::string init = "random";
  unsigned long long seed = 1;
  double volume_rel_tol = 1e-3;
};

struct Library {
  double particle_density_kg_m3 = 2610;
  FitSettings fit;
  std::vector<Template> templates;
  std::map<std::string, ClassStatistics> classes;  // filled by class_statistics
};

// Inputs: templates. Output: statistics per class name present.
std::map<std::string, ClassStatistics> class_statistics(const std::vector<Template>& templates);

}  // namespace clumplib
