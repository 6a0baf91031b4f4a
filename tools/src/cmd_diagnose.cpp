// rockclump diagnose --measured M --library LIB [--particles N] [--seeds K] [--noise-seeds K]
//   [--candidates a,b] [--jobs J] [--json] [-o FILE]: calibrates the study's baseline model,
// shows what it gets wrong, names the cause among the candidate extensions and measures the
// gain (docs/calibration.md).
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "clumplib/atomic_write.h"
#include "commands.h"
#include "dem/dem_error.h"
#include "dem/diagnose.h"
#include "library_builder.h"
#include "measured_io.h"

namespace rockclump_cli {

namespace {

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

}  // namespace

Runner add_diagnose(CLI::App& app) {
  struct Args {
    std::string measured, library, out;
    int particles = -1, seeds = 1, noise_seeds = 3, jobs = 2;
    std::vector<std::string> candidates;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c =
      app.add_subcommand("diagnose", "Find what the calibrated model gets wrong, and why");
  c->add_option("--measured", a->measured, "measured-data file (docs/calibration.md)")->required();
  c->add_option("--library", a->library, "clump library")->required();
  c->add_option("--particles", a->particles,
                "clumps per test (default: the file's setup.particles, else 60)");
  c->add_option("--seeds", a->seeds, "insertion seeds per lab run (default 1)");
  c->add_option("--noise-seeds", a->noise_seeds, "seeds of the noise estimate (default 3)");
  c->add_option("--candidates", a->candidates, "extensions to try (default: all)")->delimiter(',');
  c->add_option("--jobs", a->jobs, "tests run side by side (default 2)");
  c->add_flag("--json", a->json, "print the diagnosis as JSON");
  c->add_option("-o,--out", a->out, "also write the diagnosis JSON here");
  return [a]() -> int {
    dem::MeasuredData d;
    clumplib::Library lib;
    int file_particles = 0;
    if (!read_measured_and_library(a->measured, a->library, d, file_particles, lib))
      return kExitBadInput;
    if (a->seeds < 1 || a->jobs < 1 || a->noise_seeds < 2)
      return print_error("--seeds/--jobs/--noise-seeds", "must be at least 1 (noise: 2)", ""), 2;
    for (const auto& n : a->candidates) {
      bool known = false;
      for (const auto& e : dem::extension_registry()) known = known || n == e.name;
      if (!known) return print_error("--candidates", "unknown extension '" + n + "'", ""), 2;
    }
    dem::DiagnoseOptions o;
    o.lab.particles = a->particles >= 0 ? a->particles : (file_particles > 0 ? file_particles : 60);
    o.lab.seeds = a->seeds;
    o.lab.jobs = a->jobs;
    o.noise_seeds = a->noise_seeds;
    o.candidates = a->candidates;
    o.lab.progress = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };
    try {
      const dem::Diagnosis dg = dem::diagnose(lib, d, o);
      const nlohmann::json j = diagnosis_json(dg);
      if (!a->out.empty()) clumplib::atomic_write(a->out, j.dump(1) + "\n");
      if (a->json)
        std::cout << j.dump() << "\n";
      else
        print_diagnosis(dg);
    } catch (const dem::DemError& e) {
      print_error(a->measured, e.what(), e.hint());
      return kExitBadInput;
    }
    return kExitOk;
  };
}

}  // namespace rockclump_cli
