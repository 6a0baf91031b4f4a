// Measured bulk data (docs/calibration.md): the material and each lab test's results, every
// scalar with its standard uncertainty, and the curves (compression load-displacement, hopper
// mass-time). tools/ reads and writes the JSON file; this is the plain data calibration uses.
#pragma once
#include <string>
#include <vector>

#include "dem/experiment.h"

namespace dem {

// One measured scalar, e.g. fill.bulk_density_kg_m3 = 1357 +- 20.
struct Response {
  std::string experiment;  // "material" or an experiment name (fill, repose, ...)
  std::string quantity;    // a scalar that experiment reports, e.g. "bulk_density_kg_m3"
  double value = 0;
  double uncertainty = 0;  // one standard uncertainty, > 0, same unit as value
  std::string key() const { return experiment + "." + quantity; }
};

struct MeasuredCurve {
  std::string experiment;
  Curve curve;
};

struct MeasuredData {
  std::string source;  // where the numbers come from (a paper, a lab, rockclump measure)
  // The particles' equivalent diameter (m) when the data give it, else 0: a check on the size
  // of the scans calibrated against them (their unit).
  double equivalent_diameter_m = 0;
  std::vector<Response> responses;
  std::vector<MeasuredCurve> curves;
  // Inputs: key "experiment.quantity". Output: the response or nullptr.
  const Response* find(const std::string& key) const;
  // The experiments with at least one response (not "material"), in the registry's order.
  std::vector<std::string> experiments() const;
};

// The scalars a virtual lab can measure and a measured-data file may hold: experiment.quantity.
// Throws nothing; used to validate files and to choose what to run.
std::vector<std::string> measurable_responses();

// Inputs: a response key (experiment.quantity) and a measured value. Output: empty when the
// value is physically possible, else what is wrong with it, e.g. "an angle must be 0 to 90
// degrees" (densities 10..30000 kg/m3, porosities and fractions 0..1, angles 0..90 degrees,
// friction coefficients 0..10, stiffnesses, masses and rates positive and finite).
std::string implausible(const std::string& key, double value);

}  // namespace dem
