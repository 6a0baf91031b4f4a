// Diagnosis (docs/calibration.md): calibrate the study's baseline model on a subset of the
// measured responses, predict the rest, show what it gets wrong, then re-calibrate with each
// candidate extension from a registry and name the one with a decisive gain as the cause.
//
// Every model is scored on all responses by chi2 = sum ((predicted - measured) / sigma)^2,
// sigma^2 = measurement uncertainty^2 + leverage * noise^2 (noise: the seed-to-seed spread from
// repeating the calibrated baseline with several seeds; leverage: the prediction's share of
// one seed's variance, Surrogate::leverage) and, for a held-out response, the parameters'
// uncertainty left by the calibration (J S J'); plus sum ln(sigma^2), the Gaussian likelihood's
// normalisation, so that being unsure of a response is not scored as predicting it; plus ln(n)
// per free parameter (the Bayesian information criterion, Schwarz 1978): an extension must buy
// its extra parameter. A difference of 10 in that score is "very strong" evidence (Kass &
// Raftery 1995) and is what `decisive` means here.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "dem/calibrate.h"

namespace dem {

// A candidate extension of the baseline model: what it switches and which parameters it frees.
struct Extension {
  const char* name;
  const char* summary;
  // Changes the baseline microproperties (a model switch, a fixed value taken from the data).
  void (*apply)(Microproperties& m, const MeasuredData& measured);
  std::vector<std::string> adds;     // microproperties made free
  std::vector<std::string> removes;  // baseline free microproperties it fixes
  // The response it also calibrates on: the first of these the data holds, in order of preference.
  std::vector<std::string> fit_add;
  std::vector<std::string> fit_drop;  // responses it no longer calibrates on
};

// overlap_mass, hertz_mindlin, rolling_resistance, wall_friction.
const std::vector<Extension>& extension_registry();

// The registry entry of that name, or null.
const Extension* find_extension(const std::string& name);

// Inputs: an extension, the baseline's free microproperties. Output: the extended model's free
// microproperties: the baseline's without those it fixes, then those it adds.
std::vector<std::string> extended_free(const Extension& e, const std::vector<std::string>& free);

struct ModelFit {
  std::string name;  // "baseline" or an extension
  Microproperties micro;
  LabResult lab;  // the last verified run at the calibrated microproperties
  // Each response as the model predicts it at its calibrated microproperties: the surrogate
  // refitted to every run of the model's family (the verified ones included), which averages
  // their noise; leverage: its variance in units of one seed's.
  std::map<std::string, double> predicted, leverage;
  std::map<std::string, double> sigma;  // of each residual (see evaluate in diagnose.cpp)
  std::vector<std::string> free, fit_keys;
  double chi2 = 0, score = 0;
  bool converged = false;
};

struct Finding {
  Response measured;
  double initial = 0, initial_error_pct = 0;  // the study's start
  double baseline = 0, extended = 0;          // simulated
  double baseline_z = 0, extended_z = 0;      // residual / sigma
  double baseline_error_pct = 0, extended_error_pct = 0;
  double noise_pct = 0;  // sigma of the residual in % of measured
  bool fitted_baseline = false, fitted_extended = false;
};

struct Diagnosis {
  // The study's start (calibrate.h initial_microproperties: the measured particle density and
  // wall friction, friction tan(angle of repose)) run with the noise seeds: the study's
  // "initial DEM" column.
  Microproperties initial_micro;
  LabResult initial;
  ModelFit baseline;
  std::vector<ModelFit> candidates;   // in registry order
  std::string cause = "none";         // an extension's name or "none"
  std::string best;                   // the best-scoring candidate (even when not decisive)
  double score_gain = 0;              // baseline score - best candidate score
  std::vector<Finding> findings;      // per response, against the best candidate
  std::vector<std::string> patterns;  // what the baseline gets wrong, in words
  std::vector<std::string> notes;     // what cannot be told apart, and which test would tell
  double heldout_chi2_baseline = 0, heldout_chi2_extended = 0;  // over responses neither fits
  int heldout_count = 0;
  SeedNoise noise;
  double wall_s = 0;
};

struct DiagnoseOptions {
  LabOptions lab;
  int noise_seeds = 3;  // the study's start is run with this many seeds for the noise
  double decisive = 10;
  int max_rounds = 3;           // verified optima per model's calibration (CalibrationOptions)
  bool surrogate_bend = false;  // CalibrationOptions::surrogate_bend, also in the scoring
  // Lab runs made before with the same lab options (e.g. by the study's calibration): each
  // model's surrogate also fits those of its family, so fewer new runs are needed. Runs that
  // lack one of the measured responses are not used.
  std::vector<LabRun> previous;
  std::vector<std::string> candidates;  // empty: the whole registry
};

// The baseline's calibration subset: bulk density, angle of repose, bulk stiffness and wall
// friction (the study's four); the rest (the measured particle density among them) held out.
std::vector<std::string> baseline_fit_keys();
// The first of baseline_fit_keys() the measured data lack, or "" when they hold all four (a
// diagnosis needs them all).
std::string unmeasured_baseline_key(const MeasuredData& measured);

// Inputs: library, measured data, options. Output: the diagnosis. Throws DemError when the
// measured data lacks one of the baseline's calibration responses.
Diagnosis diagnose(const clumplib::Library& lib, const MeasuredData& measured,
                   const DiagnoseOptions& o);

}  // namespace dem
