#include "calibration_jobs.h"

#include <cmath>
#include <cstdio>

#include "dem/dem_error.h"
#include "measured_io.h"

namespace rockclump_cli {

CalibrationOutcome calibrate_measured(const clumplib::Library& lib, const dem::MeasuredData& d,
                                      const std::string& method, const dem::Extension* extension,
                                      const dem::CalibrationOptions& o) {
  dem::Microproperties start = dem::initial_microproperties(d);
  std::vector<std::string> free = {"particle_density_kg_m3", "friction", "wall_friction", "kn_N_m"};
  if (extension) {
    extension->apply(start, d);
    free = dem::extended_free(*extension, free);
  }
  const auto order = dem::calibration_order(free, d);
  CalibrationOutcome out;
  out.order = order;
  std::vector<dem::LabRun> runs;
  if (method != "joint") {
    out.stepwise = dem::calibrate_stepwise(lib, d, start, order, o);
    runs = out.stepwise.runs;
    start = out.stepwise.final;
    out.tables["stepwise"] = tables_json(out.stepwise);
    out.final = out.stepwise;
  }
  if (method != "stepwise") {
    std::vector<dem::FreeParameter> fp;
    std::vector<std::string> fit;
    for (const auto& [n, k] : order) fp.push_back(dem::free_parameter(n)), fit.push_back(k);
    out.final = dem::calibrate_joint(lib, d, start, fp, fit, o, runs);
    out.tables["joint"] = tables_json(out.final);
  }
  return out;
}

nlohmann::json lab_runs_json(const std::vector<dem::LabRun>& runs) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& r : runs) {
    nlohmann::json m = {{"mass_model", r.micro.mass_model},
                        {"normal", r.micro.normal},
                        {"spheres_per_clump", r.micro.spheres_per_clump},
                        {"poisson_ratio", r.micro.poisson_ratio}};
    for (const auto& n : dem::microproperty_names()) m[n] = r.micro.get(n);
    j.push_back(
        {{"micro", m}, {"value", r.lab.value}, {"spread", r.lab.spread}, {"seeds", r.lab.seeds}});
  }
  return j;
}

std::vector<dem::LabRun> lab_runs_from_json(const nlohmann::json& j) {
  std::vector<dem::LabRun> runs;
  try {
    for (const auto& e : j) {
      dem::LabRun r;
      const auto& m = e.at("micro");
      r.micro.mass_model = m.at("mass_model").get<std::string>();
      r.micro.normal = m.at("normal").get<std::string>();
      r.micro.spheres_per_clump = m.at("spheres_per_clump").get<int>();
      r.micro.poisson_ratio = m.at("poisson_ratio").get<double>();
      for (const auto& n : dem::microproperty_names()) r.micro.set(n, m.at(n).get<double>());
      r.lab.value = e.at("value").get<std::map<std::string, double>>();
      r.lab.spread = e.at("spread").get<std::map<std::string, double>>();
      r.lab.seeds = e.at("seeds").get<int>();
      runs.push_back(r);
    }
  } catch (const nlohmann::json::exception& e) {
    throw dem::DemError(std::string("lab runs: ") + e.what(), "run the calibration again");
  }
  return runs;
}

nlohmann::json apply_size_correction(const clumplib::Library& lib, const dem::MeasuredData& d,
                                     int measured_particles, dem::LabOptions& lab, bool enabled) {
  nlohmann::json j = {{"applied", false},
                      {"measured_particles", measured_particles},
                      {"lab_particles", lab.particles}};
  if (!enabled || measured_particles == lab.particles) return j;
  // It corrects the fill's bulk density and porosity alone: without them it is minutes of
  // full-size fills for nothing.
  const bool fill_measured = d.find("fill.bulk_density_kg_m3") || d.find("fill.porosity");
  if (!fill_measured) {
    j["reason"] = "no fill response measured";
    return j;
  }
  auto size = [](int n) {
    return n == 0 ? std::string("full size") : std::to_string(n) + " clumps";
  };
  std::fprintf(stderr, "size correction: the fill test at %s and at %s (minutes)\n",
               size(measured_particles).c_str(), size(lab.particles).c_str());
  const dem::SizeCorrection c =
      dem::size_correction(lib, dem::initial_microproperties(d), measured_particles, lab);
  lab.bulk_density_factor = c.factor;
  std::fprintf(stderr,
               "size correction: the fill test gives %.0f kg/m3 at %s and %.0f at %s (%d seeds): "
               "the lab's bulk density is multiplied by %.4f\n",
               c.measured_size_kg_m3, size(measured_particles).c_str(), c.lab_size_kg_m3,
               size(lab.particles).c_str(), c.lab_seeds, c.factor);
  j["applied"] = true;
  j["measured_size_bulk_density_kg_m3"] = c.measured_size_kg_m3;
  j["lab_size_bulk_density_kg_m3"] = c.lab_size_kg_m3;
  j["lab_seeds"] = c.lab_seeds;
  j["factor"] = c.factor;
  j["wall_seconds"] = c.wall_s;
  return j;
}

bool size_correction_from_json(const nlohmann::json& j, dem::LabOptions& lab) {
  if (!j.is_object() || !j.contains("applied") || !j["applied"].is_boolean()) return false;
  if (!j["applied"].get<bool>()) return true;
  if (!j.contains("factor") || !j["factor"].is_number()) return false;
  const double f = j["factor"].get<double>();
  if (!(f > 0.5 && f < 2)) return false;
  lab.bulk_density_factor = f;
  return true;
}

nlohmann::json tables_json(const dem::CalibrationResult& c) {
  nlohmann::json j;
  j["method"] = c.method;
  j["converged"] = c.converged;
  for (const auto& r : c.microproperties)
    j["microproperties"].push_back({{"name", r.name}, {"initial", r.initial}, {"final", r.final}});
  for (const auto& r : c.responses) {
    nlohmann::json row = {{"name", r.name}, {"measured", r.measured}, {"fitted", r.fitted}};
    row["initial"] = std::isfinite(r.initial) ? nlohmann::json(r.initial) : nlohmann::json();
    row["final"] = std::isfinite(r.final) ? nlohmann::json(r.final) : nlohmann::json();
    if (std::isfinite(r.initial))
      row["initial_error_pct"] = 100 * (r.initial - r.measured) / r.measured;
    if (std::isfinite(r.final)) row["final_error_pct"] = 100 * (r.final - r.measured) / r.measured;
    j["responses"].push_back(row);
  }
  j["log"] = c.log;
  j["lab_runs"] = c.runs.size();
  return j;
}

void print_tables(const dem::CalibrationResult& c) {
  std::printf("%s calibration (%zu lab runs%s)\n", c.method.c_str(), c.runs.size(),
              c.converged ? "" : ", not converged");
  for (const auto& l : c.log) std::printf("  %s\n", l.c_str());
  std::printf("Table 2: microproperties\n  %-26s %12s %12s\n", "", "initial", "final");
  for (const auto& r : c.microproperties)
    std::printf("  %-26s %12.4g %12.4g\n", r.name.c_str(), r.initial, r.final);
  std::printf("Table 3: bulk responses\n  %-44s %10s %18s %18s\n", "", "measured", "initial (err)",
              "final (err)");
  for (const auto& r : c.responses)
    std::printf("  %-44s %10.4g %10.4g (%+5.1f%%) %10.4g (%+5.1f%%)%s\n", r.name.c_str(),
                r.measured, r.initial, 100 * (r.initial - r.measured) / r.measured, r.final,
                100 * (r.final - r.measured) / r.measured, r.fitted ? "  fitted" : "");
}

nlohmann::json fit_json(const dem::ModelFit& f) {
  return {{"name", f.name},
          {"chi2", f.chi2},
          {"score", f.score},
          {"free", f.free},
          {"fit", f.fit_keys},
          {"sigma", f.sigma},
          {"predicted", f.predicted},
          {"converged", f.converged},
          {"properties", properties_json(f.micro)}};
}

nlohmann::json diagnosis_json(const dem::Diagnosis& d) {
  nlohmann::json j;
  j["cause"] = d.cause;
  j["best_candidate"] = d.best;
  j["baseline"] = fit_json(d.baseline);
  j["initial"] = {{"properties", properties_json(d.initial_micro)}, {"responses", d.initial.value}};
  for (const auto& c : d.candidates) j["candidates"].push_back(fit_json(c));
  for (const auto& f : d.findings)
    j["findings"].push_back({{"response", f.measured.key()},
                             {"measured", f.measured.value},
                             {"uncertainty", f.measured.uncertainty},
                             {"initial", f.initial},
                             {"initial_error_pct", f.initial_error_pct},
                             {"baseline", f.baseline},
                             {"extended", f.extended},
                             {"baseline_error_pct", f.baseline_error_pct},
                             {"extended_error_pct", f.extended_error_pct},
                             {"baseline_z", f.baseline_z},
                             {"extended_z", f.extended_z},
                             {"noise_pct", f.noise_pct},
                             {"fitted_baseline", f.fitted_baseline},
                             {"fitted_extended", f.fitted_extended}});
  j["gain"] = {{"score", d.score_gain},
               {"heldout_chi2_baseline", d.heldout_chi2_baseline},
               {"heldout_chi2_extended", d.heldout_chi2_extended},
               {"heldout_responses", d.heldout_count}};
  j["patterns"] = d.patterns;
  j["notes"] = d.notes;
  j["noise"] = d.noise;
  j["wall_seconds"] = d.wall_s;
  return j;
}

void print_diagnosis(const dem::Diagnosis& d) {
  std::printf("models (score = chi2 + ln(n) per free parameter; lower is better)\n");
  auto line = [](const dem::ModelFit& f) {
    std::printf("  %-20s chi2 %9.2f  score %9.2f  free %zu\n", f.name.c_str(), f.chi2, f.score,
                f.free.size());
  };
  line(d.baseline);
  for (const auto& c : d.candidates) line(c);
  std::printf("\n%-44s %10s %10s %11s %11s %16s %8s\n", "response", "measured", "initial",
              "baseline", d.best.c_str(), "error % b > e", "sigma %");
  for (const auto& f : d.findings)
    std::printf("  %-42s %10.4g %10.4g %10.4g%s %10.4g%s %+7.1f > %+6.1f %7.1f\n",
                f.measured.key().c_str(), f.measured.value, f.initial, f.baseline,
                f.fitted_baseline ? "*" : " ", f.extended, f.fitted_extended ? "*" : " ",
                f.baseline_error_pct, f.extended_error_pct, f.noise_pct);
  std::printf("  (* fitted by that model's calibration; the rest are predictions)\n\n");
  std::printf("what the baseline gets wrong:\n");
  if (d.patterns.empty()) std::printf("  nothing beyond the noise\n");
  for (const auto& p : d.patterns) std::printf("  - %s\n", p.c_str());
  for (const auto& n : d.notes) std::printf("note: %s\n", n.c_str());
  std::printf("\ncause: %s (score gain %.1f over the baseline; decisive above 10)\n",
              d.cause.c_str(), d.score_gain);
  std::printf("held-out chi2 over %d responses: baseline %.2f, %s %.2f\n", d.heldout_count,
              d.heldout_chi2_baseline, d.best.c_str(), d.heldout_chi2_extended);
}

}  // namespace rockclump_cli
