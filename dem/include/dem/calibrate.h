// Calibration of microproperties to measured bulk data (docs/calibration.md), two ways:
//  - calibrate_stepwise: the study's procedure (Coetzee & Nel 2014, sec. 4): one microproperty
//    at a time against one response, by a sweep and linear interpolation, in a fixed order,
//    repeated until the changes settle;
//  - calibrate_joint: all free microproperties at once, by NLopt on a surrogate (a linear model
//    of each response in the parameters, log-scaled where a parameter scales a response) fitted
//    to the lab runs made so far; each optimum is run and added to the fit, so the surrogate is
//    only trusted where it has been checked. DEM runs are noisy and costly, so the optimiser
//    never sees them directly.
#pragma once
#include <Eigen/Dense>
#include <map>
#include <string>
#include <vector>

#include "clumplib/Library.h"
#include "dem/measured.h"
#include "dem/microproperties.h"
#include "dem/virtual_lab.h"

namespace dem {

// A microproperty calibration may change, with its range and sweep step.
struct FreeParameter {
  std::string name;       // a microproperty name
  double lo = 0, hi = 0;  // bounds
  bool log_scale = true;  // the surrogate is linear in log(value) (false: in value)
  double step = 1.4;      // sweep step: a factor (log scale) or an increment
};

// The defaults for a microproperty (bounds and step), e.g. friction 0.05..2, x1.4.
FreeParameter free_parameter(const std::string& name);

// One lab run, kept so that later fits can reuse it.
struct LabRun {
  Microproperties micro;
  LabResult lab;
};

// The seed-to-seed standard deviation of one seed's response, per response key (estimated by
// repeating one run with several seeds); the simulation's share of each residual's uncertainty.
using SeedNoise = std::map<std::string, double>;

// The uncertainty of a residual between measured r and a simulated value whose variance is
// `share` times one seed's (1 / seeds for a mean over seeds, the leverage for a surrogate's
// prediction): sqrt(u_measured^2 + share noise^2).
double residual_sigma(const Response& r, const SeedNoise& noise, double share);

// What physics says of a response's slope in a parameter before any run (docs/calibration.md):
// in the stiff limit (overlaps a tiny fraction of a particle's size, as at every stiffness the
// calibration reaches) the packing's geometry depends on neither the particle density nor the
// contact stiffness, since every force scales with the weight and the stiffness drops out;
// the bulk density is then proportional to the particle density, the bulk stiffness nearly
// proportional to kn (less the rearrangements, which do not scale: 0.68 measured) and to
// E^(2/3) for Hertzian contacts (K ~ E^2/3 F^1/3); a clump between platens likewise (kn^1,
// E^(2/3)). Friction shapes the packing itself, and how much is what the runs measure: it has
// no prior, but for the roll-off test, which is built so that only shape and rolling resistance
// act (its slope in every other parameter is zero). Slopes are d(transformed response)/
// d(coordinate), as in Surrogate::slope. Output: true with the prior's mean and standard
// deviation, false when physics says nothing.
bool slope_prior(const std::string& key, const std::string& param, double& mean, double& sd);

// A linear model of each response in the free parameters' coordinates (log or linear), fitted
// by weighted least squares to runs (a run's weight is its number of seeds); responses in
// *_kg_m3, *_N_m and *_kg_s are modelled in log. Near the runs, its prediction averages their
// noise: a response's prediction at m has the variance noise^2 * leverage(m) (one seed's
// variance times x' (X' W X + P)^-1 x, x the design row at m). With the seed noise known, the
// slopes with a physical prior (slope_prior) are the posterior's: the runs' evidence weighed
// against the prior's (P = noise^2 / sd^2 on those slopes), so that one step along kn whose
// bulk stiffness moved less than its seed noise cannot give that stiffness a falling slope.
// Along a parameter taken in its own units (log_scale false: the rolling coefficient mu_r) a
// response may bend, and a straight line does not follow it: from mu_r 0 to 0.3 the roll-off's
// onset angle rises 5 deg and then stays, while its run-out stays and then rises
// (docs/calibration.md). With `bend`, once the runs hold three or more values of such a
// parameter, the prediction adds a smooth correction along it: a Gaussian process fitted to the
// residuals of the straight line (squared-exponential, correlation length the parameter's step,
// each run's noise its seed noise over its seeds, the amplitude by maximum likelihood, so zero
// when the residuals are noise alone). Slopes and leverage are the straight line's. The bend is
// off by default: in the rolling hidden-effect case it follows the lab but scored worse than the
// straight line at both hidden seeds tried (docs/calibration.md).
class Surrogate {
 public:
  // Inputs: runs, parameters, response keys; `known` (may be null): a surrogate whose slopes
  // are taken for the parameters it has, so that a model family with only a few runs of its
  // own (an extension) fits just its intercepts and its new parameters' slopes (the known
  // slopes' own uncertainty is not carried); `noise` (may be null or lack a key: then no
  // prior for that response). Throws DemError when no run measured a key.
  static Surrogate fit(const std::vector<LabRun>& runs, const std::vector<FreeParameter>& params,
                       const std::vector<std::string>& keys, const Surrogate* known,
                       const SeedNoise* noise = nullptr, bool bend = false);
  double predict(const std::string& key, const Microproperties& m) const;
  double leverage(const std::string& key, const Microproperties& m) const;
  // d(transformed response)/d(coordinate) for a parameter, 0 when unknown.
  double slope(const std::string& key, const std::string& param) const;

 private:
  struct Model {
    std::vector<double> coef;    // intercept, slope per parameter
    std::vector<int> unknown;    // parameters fitted from the runs
    std::vector<double> centre;  // mean coordinate of each unknown parameter over the runs
    Eigen::MatrixXd inverse;     // (X' W X)^-1 over intercept and unknown slopes
    // The bend along linear-scale parameters (empty when none): which, their correlation
    // lengths, the runs' coordinates along them (runs x bend), K^-1 res and the amplitude.
    std::vector<int> bend;
    std::vector<double> bend_length;
    Eigen::MatrixXd bend_at;
    Eigen::VectorXd bend_weight;
    double bend_variance = 0;
  };
  static void fit_bend(Model& model, const std::vector<FreeParameter>& params,
                       const std::vector<const LabRun*>& have, const Eigen::VectorXd& res,
                       double noise_t);
  double bend(const Model& md, const Microproperties& m) const;
  std::vector<FreeParameter> params_;
  std::map<std::string, Model> models_;
};

struct CalibrationOptions {
  LabOptions lab;
  int max_rounds = 3;           // stepwise: passes over the order; joint: verified optima
  SeedNoise noise;              // may be empty (then only the measurement uncertainty counts)
  bool surrogate_bend = false;  // joint: the surrogate's bend along mu_r (Surrogate::fit)
};

// One row of the study's Table 2 (microproperties) or Table 3 (responses).
struct CalibrationRow {
  std::string name;
  double initial = 0, final = 0, measured = 0;  // measured: Table 3 only
  bool fitted = false;                          // Table 3: a response the calibration matched
};

struct CalibrationResult {
  std::string method;  // "stepwise" or "joint"
  Microproperties initial, final;
  LabResult initial_lab, final_lab;
  std::vector<CalibrationRow> microproperties, responses;  // Tables 2 and 3
  std::vector<LabRun> runs;                                // every run made, in order
  std::vector<std::string> log;                            // one line per step
  bool converged = false;
};

// Inputs: library, measured data, initial microproperties, the (parameter, response key) pairs
// in calibration order, options. Output: the calibration. Each pass sweeps one parameter over
// (value / step, value, value * step) or the linear equivalent, interpolates linearly to the
// measured response (clamped to the bounds), and moves on. Throws DemError for a response the
// measured data lacks.
CalibrationResult calibrate_stepwise(const clumplib::Library& lib, const MeasuredData& measured,
                                     const Microproperties& initial,
                                     const std::vector<std::pair<std::string, std::string>>& order,
                                     const CalibrationOptions& o);

// Inputs: library, measured data, initial (the surrogate's first centre), the free parameters,
// the response keys to fit, options, and runs already made (reused when they belong to the
// same model family, i.e. the same mass model and normal law; `known` supplies slopes as in
// Surrogate::fit). Output: the calibration; result.runs holds only the new runs.
CalibrationResult calibrate_joint(const clumplib::Library& lib, const MeasuredData& measured,
                                  const Microproperties& initial,
                                  const std::vector<FreeParameter>& free,
                                  const std::vector<std::string>& fit_keys,
                                  const CalibrationOptions& o, const std::vector<LabRun>& previous,
                                  const Surrogate* known = nullptr);

// The study's calibration order (sec. 4): each free microproperty against the response it mostly
// sets (particle density: bulk density; friction: angle of repose; wall friction: the tilt test;
// kn or E: bulk stiffness; rolling friction: the roll-off angle when measured). Inputs: the free
// microproperties, in the order wanted; measured data. Output: (microproperty, response key)
// pairs for the responses the data hold: a microproperty whose response is not measured is left
// out, and so held at its start (a lab that measured only the tilt test calibrates the wall
// friction alone; such data were refused). Throws DemError when none is measured.
std::vector<std::pair<std::string, std::string>> calibration_order(
    const std::vector<std::string>& free, const MeasuredData& measured);

// The study's initial microproperties from measured data (Table 2, first column): friction
// tan(angle of repose), wall friction and particle density as measured, kn 1.72 MN/m and
// damping 0.05 (restitution 0.85).
Microproperties initial_microproperties(const MeasuredData& measured);

}  // namespace dem
