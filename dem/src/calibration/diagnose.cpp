#include "dem/diagnose.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "calibration_util.h"
#include "dem/dem_error.h"

namespace dem {

namespace {

const char* kWallTest = "wall-friction.friction_coefficient";
const char* kDensity = "material.particle_density_kg_m3";

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[320];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// The residual in units of its uncertainty (log scale for scaling responses, as calibrated).
double z_of(const Response& r, double predicted, double sigma) {
  if (log_response(r.key()))
    return (std::log(predicted) - std::log(r.value)) / (sigma / std::abs(r.value));
  return (predicted - r.value) / sigma;
}

double z_of(const Response& r, const ModelFit& f) {
  return z_of(r, f.predicted.at(r.key()), f.sigma.at(r.key()));
}

// Free parameters that count against a model: the wall friction is measured directly by the
// tilt test and the particle density by weighing and scanning, so while those measurements are
// among the fitted responses they are measurements, not parameters tuned to the bulk responses.
int counted(const ModelFit& f) {
  int k = static_cast<int>(f.free.size());
  if (contains(f.free, "wall_friction") && contains(f.fit_keys, kWallTest)) --k;
  if (contains(f.free, "particle_density_kg_m3") && contains(f.fit_keys, kDensity)) --k;
  return k;
}

// Predictions from the surrogate refitted to the family's runs, their uncertainties, and the
// score. A prediction's sigma combines the measurement's uncertainty, the seed noise it
// carries (leverage * noise^2) and, for a response the model was not fitted to, what the
// calibration leaves uncertain in the parameters: J S J' with S = (Jf' W Jf + P)^-1 the
// parameters' covariance from the fitted responses (Jf their slopes on the surrogate, W their
// weights, P the calibration's prior) and J the response's slopes.
void evaluate(ModelFit& f, const std::vector<LabRun>& family, const Surrogate* known,
              const MeasuredData& d, const SeedNoise& noise, bool bend) {
  std::vector<FreeParameter> free;
  for (const auto& n : f.free) free.push_back(free_parameter(n));
  std::vector<std::string> keys;
  for (const Response& r : d.responses) keys.push_back(r.key());
  const Surrogate s = Surrogate::fit(family, free, keys, known, &noise, bend);
  // Relative sigma for responses modelled in log.
  auto scale = [](const Response& r) { return log_response(r.key()) ? std::abs(r.value) : 1.0; };
  std::map<std::string, double> sigma_t;
  for (const Response& r : d.responses) {
    f.predicted[r.key()] = s.predict(r.key(), f.micro);
    f.leverage[r.key()] = s.leverage(r.key(), f.micro);
    sigma_t[r.key()] = residual_sigma(r, noise, f.leverage[r.key()]) / scale(r);
  }
  const int p = static_cast<int>(free.size());
  Eigen::MatrixXd info = Eigen::MatrixXd::Zero(p, p);
  for (int i = 0; i < p; ++i) {
    const double prior = free[i].log_scale ? 1.5 : 0.5;
    info(i, i) = 1 / (prior * prior);
  }
  for (const std::string& k : f.fit_keys) {
    Eigen::VectorXd J(p);
    for (int i = 0; i < p; ++i) J(i) = s.slope(k, free[i].name);
    info += J * J.transpose() / (sigma_t[k] * sigma_t[k]);
  }
  const Eigen::MatrixXd cov = info.inverse();
  f.chi2 = 0;
  double log_var = 0;  // sum of ln(sigma^2): the Gaussian likelihood's normalisation
  for (const Response& r : d.responses) {
    double var = sigma_t[r.key()] * sigma_t[r.key()];
    if (!contains(f.fit_keys, r.key())) {
      Eigen::VectorXd J(p);
      for (int i = 0; i < p; ++i) J(i) = s.slope(r.key(), free[i].name);
      var += J.dot(cov * J);
    }
    f.sigma[r.key()] = std::sqrt(var) * scale(r);
    const double z = z_of(r, f);
    f.chi2 += z * z;
    log_var += std::log(var);
  }
  // -2 ln(likelihood) up to a constant, chi2 + sum ln(sigma^2), not chi2 alone: with chi2 alone a
  // model that is merely unsure of a response (a large J S J' from a poorly constrained
  // parameter) scores as if it had predicted it. Plus ln(n) per counted parameter (BIC).
  f.score = f.chi2 + log_var + counted(f) * std::log(static_cast<double>(d.responses.size()));
}

// The runs that sample the model at m with those microproperties free (same_model).
std::vector<LabRun> family_of(const std::vector<LabRun>& runs, const Microproperties& m,
                              const std::vector<std::string>& free) {
  std::vector<LabRun> out;
  for (const LabRun& r : runs)
    if (same_model(r.micro, m, free)) out.push_back(r);
  return out;
}

void no_change(Microproperties&, const MeasuredData&) {}

}  // namespace

const std::vector<Extension>& extension_registry() {
  static const std::vector<Extension> table = {
      {"overlap_mass",
       "clump mass from the mesh (mass model `mesh`) instead of every sphere at the particle "
       "density: the measured particle density is used as it is, no longer calibrated",
       [](Microproperties& m, const MeasuredData& d) {
         m.mass_model = "mesh";
         if (const Response* r = d.find(kDensity)) m.particle_density_kg_m3 = r->value;
       },
       {},
       {"particle_density_kg_m3"},
       {},
       {}},
      {"hertz_mindlin",
       "Hertz-Mindlin contact (stiffness growing with overlap) instead of linear springs; "
       "Young's modulus replaces kn",
       [](Microproperties& m, const MeasuredData&) {
         m.normal = "hertz_mindlin";
         // The modulus whose Hertzian stiffness, 2 E* sqrt(R* overlap), equals kn for a 5 mm
         // contact radius at an overlap of 1e-3 R*: a start; the step along E sets the scale.
         m.youngs_modulus_Pa =
             m.kn_N_m * 2 * (1 - m.poisson_ratio * m.poisson_ratio) / (2 * 0.005 * std::sqrt(1e-3));
       },
       {"youngs_modulus_Pa"},
       {"kn_N_m"},
       {},
       {}},
      {"rolling_resistance",
       "EPSD2 rolling resistance at every contact, coefficient mu_r free",
       [](Microproperties& m, const MeasuredData&) { m.rolling_friction = 0; },
       {"rolling_friction"},
       {},
       rolling_fit_keys(),
       {}},
      {"wall_friction",
       "wall friction free (fitted to the bulk responses) instead of taken from the tilt test",
       no_change,
       {"wall_friction"},
       {},
       {},
       {kWallTest}},
  };
  return table;
}

const Extension* find_extension(const std::string& name) {
  for (const Extension& e : extension_registry())
    if (name == e.name) return &e;
  return nullptr;
}

std::vector<std::string> extended_free(const Extension& e, const std::vector<std::string>& free) {
  std::vector<std::string> names;
  for (const auto& n : free)
    if (!contains(e.removes, n)) names.push_back(n);
  for (const auto& n : e.adds)
    if (!contains(names, n)) names.push_back(n);
  return names;
}

std::vector<std::string> baseline_fit_keys() {
  return {"fill.bulk_density_kg_m3", "repose.angle_deg", "compression.bulk_stiffness_full_size_N_m",
          kWallTest};
}

std::string unmeasured_baseline_key(const MeasuredData& measured) {
  for (const std::string& k : baseline_fit_keys())
    if (!measured.find(k)) return k;
  return "";
}

Diagnosis diagnose(const clumplib::Library& lib, const MeasuredData& d, const DiagnoseOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  Diagnosis out;
  if (const std::string k = unmeasured_baseline_key(d); !k.empty())
    throw DemError("the measured data has no " + k,
                   "the baseline is calibrated on bulk density, angle of repose, bulk "
                   "stiffness and wall friction");
  auto say = [&](const std::string& s) {
    if (o.lab.progress) o.lab.progress(s);
  };
  // a. The baseline: the study's model (linear contact, no rolling resistance, `uncorrected`
  // mass) with particle density, friction and kn free, the wall friction from the tilt test.
  Microproperties start = initial_microproperties(d);
  start.mass_model = "uncorrected";
  start.normal = "linear";
  start.rolling_friction = 0;
  const std::vector<std::string> base_free = {"particle_density_kg_m3", "friction", "kn_N_m",
                                              "wall_friction"};
  std::vector<FreeParameter> free;
  for (const auto& n : base_free) free.push_back(free_parameter(n));
  std::vector<std::string> keys, base_fit;
  for (const Response& r : d.responses) keys.push_back(r.key());
  for (const std::string& k : baseline_fit_keys())
    if (d.find(k)) base_fit.push_back(k);
  // The noise first: the start repeated with several seeds (its mean is the first run of the
  // baseline's design, weighing as many runs as it has seeds).
  say("the baseline's start with " + std::to_string(o.noise_seeds) + " seeds, for the noise");
  LabOptions lo = o.lab;
  lo.seeds = std::max(2, o.noise_seeds);
  const LabResult repeat = run_lab(lib, start, keys, lo);
  for (const auto& [k, sp] : repeat.spread) out.noise[k] = sp;
  out.initial_micro = start;
  out.initial = repeat;
  CalibrationOptions co;
  co.lab = o.lab;
  co.max_rounds = o.max_rounds;
  co.surrogate_bend = o.surrogate_bend;
  co.noise = out.noise;
  say("calibrating the baseline");
  std::vector<LabRun> runs;
  for (const LabRun& r : o.previous) {
    bool complete = true;
    for (const std::string& k : keys) complete = complete && r.lab.value.count(k);
    if (complete) runs.push_back(r);
  }
  runs.push_back(LabRun{start, repeat});
  const CalibrationResult base = calibrate_joint(lib, d, start, free, base_fit, co, runs);
  runs.insert(runs.end(), base.runs.begin(), base.runs.end());
  out.baseline.name = "baseline";
  out.baseline.micro = base.final;
  out.baseline.lab = base.final_lab;
  out.baseline.free = base_free;
  out.baseline.fit_keys = base_fit;
  out.baseline.converged = base.converged;
  // (Earlier runs of another model, say the study's sweeps of the damping, are not its samples.)
  const std::vector<LabRun> base_runs = family_of(runs, base.final, base_free);
  const Surrogate base_surrogate = Surrogate::fit(base_runs, free, keys, nullptr, &out.noise);
  // The noise pooled: the start's seed-to-seed spread (seeds - 1 degrees of freedom) with the
  // scatter of all the baseline's runs about the surrogate (runs - fitted coefficients degrees
  // of freedom, each run weighed by its seeds). Two seeds alone give a spread that is often off
  // by a factor of two; the pool is steadier, and any curvature the linear surrogate misses
  // counts as noise, which errs on the side of "not decisive".
  for (const std::string& k : keys) {
    auto t_scale = [&](double v) { return log_response(k) ? std::abs(v) : 1.0; };
    const double v0 = repeat.value.at(k);
    double ss = std::pow(repeat.spread.at(k) / t_scale(v0), 2) * (lo.seeds - 1);
    double dof = lo.seeds - 1;
    int rows = 0;
    for (const LabRun& r : base_runs) {
      if (!r.lab.value.count(k)) continue;
      const double e =
          transform(k, r.lab.value.at(k)) - transform(k, base_surrogate.predict(k, r.micro));
      ss += std::max(1, r.lab.seeds) * e * e;
      ++rows;
    }
    int varied = 0;
    for (const FreeParameter& p : free) {
      double lo_v = INFINITY, hi_v = -INFINITY;
      for (const LabRun& r : base_runs)
        lo_v = std::min(lo_v, r.micro.get(p.name)), hi_v = std::max(hi_v, r.micro.get(p.name));
      varied += hi_v > lo_v;
    }
    dof += std::max(0, rows - 1 - varied);
    if (dof > 0) out.noise[k] = std::sqrt(ss / dof) * t_scale(v0);
  }
  co.noise = out.noise;
  evaluate(out.baseline, base_runs, nullptr, d, out.noise, o.surrogate_bend);

  // d. Every candidate extension, re-calibrated from the baseline's values.
  for (const Extension& e : extension_registry()) {
    if (!o.candidates.empty() && !contains(o.candidates, e.name)) continue;
    Microproperties m = base.final;
    e.apply(m, d);
    const std::vector<std::string> names = extended_free(e, base_free);
    std::vector<std::string> fit_keys;
    for (const auto& k : base_fit)
      if (!contains(e.fit_drop, k)) fit_keys.push_back(k);
    if (const std::string* k = first_measured(e.fit_add, d))
      if (!contains(fit_keys, *k)) fit_keys.push_back(*k);
    std::vector<FreeParameter> ef;
    for (const auto& n : names) ef.push_back(free_parameter(n));
    say(std::string("calibrating with ") + e.name);
    const bool same = same_family(m, base.final);
    const CalibrationResult c =
        calibrate_joint(lib, d, m, ef, fit_keys, co, runs, same ? nullptr : &base_surrogate);
    runs.insert(runs.end(), c.runs.begin(), c.runs.end());
    ModelFit f;
    f.name = e.name;
    f.micro = c.final;
    f.lab = c.final_lab;
    f.free = names;
    f.fit_keys = fit_keys;
    f.converged = c.converged;
    evaluate(f, family_of(runs, c.final, names), same ? nullptr : &base_surrogate, d, out.noise,
             o.surrogate_bend);
    out.candidates.push_back(f);
  }

  // The cause: the best-scoring extension, if it beats the baseline decisively.
  const ModelFit* best = nullptr;
  for (const ModelFit& f : out.candidates)
    if (!best || f.score < best->score) best = &f;
  if (best) {
    out.best = best->name;
    out.score_gain = out.baseline.score - best->score;
    if (out.score_gain > o.decisive) out.cause = best->name;
  }

  // b, c, e. Findings per response, against the best candidate.
  for (const Response& r : d.responses) {
    Finding f;
    f.measured = r;
    f.initial = out.initial.value.at(r.key());
    f.initial_error_pct = 100 * (f.initial - r.value) / r.value;
    f.baseline = out.baseline.predicted.at(r.key());
    f.baseline_z = z_of(r, out.baseline);
    f.baseline_error_pct = 100 * (f.baseline - r.value) / r.value;
    f.fitted_baseline = contains(out.baseline.fit_keys, r.key());
    const ModelFit& ref = best ? *best : out.baseline;
    f.noise_pct = 100 * ref.sigma.at(r.key()) / std::abs(r.value);
    if (best) {
      f.extended = best->predicted.at(r.key());
      f.extended_z = z_of(r, *best);
      f.extended_error_pct = 100 * (f.extended - r.value) / r.value;
      f.fitted_extended = contains(best->fit_keys, r.key());
      if (!f.fitted_baseline && !f.fitted_extended) {
        out.heldout_chi2_baseline += f.baseline_z * f.baseline_z;
        out.heldout_chi2_extended += f.extended_z * f.extended_z;
        ++out.heldout_count;
      }
    }
    out.findings.push_back(f);
  }
  // What the baseline gets wrong, in words.
  for (const Finding& f : out.findings) {
    if (std::abs(f.baseline_z) < 2) continue;
    const std::string k = f.measured.key();
    std::string what = k +
                       fmt(": baseline %.4g against %.4g measured (%+.1f %%, ", f.baseline,
                           f.measured.value, f.baseline_error_pct) +
                       fmt("%.1f sigma)", f.baseline_z);
    if (k == kDensity)
      what +=
          ": the calibrated particle density is far from the measured one, as when clump "
          "mass counts sphere overlaps twice";

    else if (k == "compression.stiffening" || k == "platen.stiffening")
      what += std::string(": the ") +
              (k == "platen.stiffening" ? "single clumps' load curve" : "compression curve") +
              "'s shape is left in the residuals (curvature a linear contact cannot make)";
    else if (k.rfind("hopper.", 0) == 0)
      what += ": the discharge rate is wrong at this opening";
    else if (k == "roll-off.angle_deg")
      what += ": single clumps start to move at the wrong angle (rolling, not friction)";
    else if (k == "roll-off.drop_travel_m")
      what += std::string(": single clumps go too ") +
              (f.baseline > f.measured.value ? "far" : "short a way") +
              " after a drop (rolling resistance, not friction)";
    else if (k == "roll-off.runout_time_s")
      what += std::string(": single clumps roll on too ") +
              (f.baseline < f.measured.value ? "fast" : "slowly") +
              " once started (rolling resistance, not friction)";
    out.patterns.push_back(what);
  }
  // The study's first finding: at the start, with the measured particle density, the bulk
  // density is off by more than its noise allows.
  for (const Finding& f : out.findings)
    if (f.measured.key() == "fill.bulk_density_kg_m3" && d.find(kDensity) &&
        std::abs(f.initial_error_pct) > 3 * f.noise_pct)
      out.patterns.push_back(fmt("with the measured particle density (%.0f kg/m3) the bulk density "
                                 "is %.0f kg/m3 against %.0f measured",
                                 out.initial_micro.particle_density_kg_m3, f.initial,
                                 f.measured.value) +
                             fmt(" (%+.1f %%); matching it needs a particle density of %.0f",
                                 f.initial_error_pct, out.baseline.micro.particle_density_kg_m3));
  if (out.baseline.micro.friction > 1.0)
    out.patterns.push_back(
        fmt("the angle of repose is matched only by a friction of %.2f, above "
            "what rock on rock shows (0.5 to 0.9)",
            out.baseline.micro.friction));
  int hopper_bad = 0, hopper_all = 0;
  for (const Finding& f : out.findings)
    if (f.measured.experiment == "hopper") ++hopper_all, hopper_bad += std::abs(f.baseline_z) > 2;
  if (hopper_all > 1 && hopper_bad == 1)
    out.patterns.push_back("the discharge rate is wrong for one opening only");
  // What the tests at hand cannot tell apart.
  auto considered = [&](const char* n) {
    return o.candidates.empty() || contains(o.candidates, n);
  };
  if (considered("rolling_resistance") && !first_measured(rolling_fit_keys(), d))
    out.notes.push_back(
        "rolling resistance and particle friction both raise the angle of repose: with these "
        "tests they cannot be told apart. Add the roll-off test (single clumps on a tilted "
        "plate: particle friction plays no part), which rockclump measure runs");
  if (considered("hertz_mindlin") && !d.find("platen.stiffening"))
    out.notes.push_back(
        d.find("compression.stiffening")
            ? "a Hertzian contact shows in the shape of a load curve: the bed's "
              "(compression.stiffening) scatters by several times its value at reduced size; the "
              "platen test (single clumps pressed between platens: platen.stiffening), which "
              "rockclump measure runs, shows it clump by clump"
            : "without the shape of a load curve (platen.stiffening, compression.stiffening) a "
              "Hertzian contact cannot be told from a linear one: any stiffness fits the mean "
              "slope. Add the platen test (single clumps pressed between platens), which "
              "rockclump measure runs");
  if (!d.find(kDensity))
    out.notes.push_back("without the measured particle density the overlap mass cannot be found");
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace dem
