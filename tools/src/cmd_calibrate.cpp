// rockclump calibrate --measured M --library LIB [--particles N] [--seeds K] [--method M]
//   [--extend NAME] [--json] -o PROPS.json: calibrates microproperties to measured data, the
// study's way (one at a time), jointly on a surrogate, or both (docs/calibration.md); prints the
// study's Tables 2 and 3 for this run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "clumplib/atomic_write.h"
#include "commands.h"
#include "dem/calibrate.h"
#include "dem/dem_error.h"
#include "dem/diagnose.h"
#include "library_builder.h"
#include "measured_io.h"

namespace rockclump_cli {

namespace {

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

}  // namespace

Runner add_calibrate(CLI::App& app) {
  struct Args {
    std::string measured, library, out, method = "both", extend;
    int particles = -1, seeds = 1, jobs = 2, rounds = 3;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("calibrate", "Calibrate microproperties to measured data");
  c->add_option("--measured", a->measured, "measured-data file (docs/calibration.md)")->required();
  c->add_option("--library", a->library, "clump library")->required();
  c->add_option("--particles", a->particles,
                "clumps per test (default: the file's setup.particles, else 60)");
  c->add_option("--seeds", a->seeds, "insertion seeds per lab run (default 1)");
  c->add_option("--jobs", a->jobs, "tests run side by side (default 2)");
  c->add_option("--rounds", a->rounds, "passes (stepwise) and verified optima (joint); default 3");
  c->add_option("--method", a->method, "stepwise, joint or both (default: joint from stepwise)")
      ->check(CLI::IsMember({"stepwise", "joint", "both"}));
  c->add_option("--extend", a->extend, "calibrate the baseline with this extension applied");
  c->add_flag("--json", a->json, "print the tables as JSON");
  c->add_option("-o,--out", a->out, "properties file to write")->required();
  return [a]() -> int {
    dem::MeasuredData d;
    clumplib::Library lib;
    int file_particles = 0;
    if (!read_measured_and_library(a->measured, a->library, d, file_particles, lib))
      return kExitBadInput;
    if (a->seeds < 1 || a->jobs < 1 || a->rounds < 1)
      return print_error("--seeds/--jobs/--rounds", "must be at least 1", ""), kExitBadInput;
    dem::CalibrationOptions o;
    o.lab.particles = a->particles >= 0 ? a->particles : (file_particles > 0 ? file_particles : 60);
    o.lab.seeds = a->seeds;
    o.lab.jobs = a->jobs;
    o.max_rounds = a->rounds;
    o.lab.progress = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };
    dem::Microproperties start = dem::initial_microproperties(d);
    std::vector<std::string> free = {"particle_density_kg_m3", "friction", "wall_friction",
                                     "kn_N_m"};
    if (!a->extend.empty()) {
      const dem::Extension* ext = nullptr;
      std::string names;
      for (const auto& e : dem::extension_registry()) {
        if (a->extend == e.name) ext = &e;
        names += (names.empty() ? "" : ", ") + std::string(e.name);
      }
      if (!ext) return print_error("--extend", "unknown extension '" + a->extend + "'", names), 2;
      ext->apply(start, d);
      std::vector<std::string> f;
      for (const auto& n : free)
        if (std::find(ext->removes.begin(), ext->removes.end(), n) == ext->removes.end())
          f.push_back(n);
      for (const auto& n : ext->adds)
        if (std::find(f.begin(), f.end(), n) == f.end()) f.push_back(n);
      free = f;
    }
    // The study's order: each microproperty against the response it mostly sets.
    std::vector<std::pair<std::string, std::string>> order;
    for (const auto& n : free) {
      if (n == "particle_density_kg_m3") order.push_back({n, "fill.bulk_density_kg_m3"});
      if (n == "friction") order.push_back({n, "repose.angle_deg"});
      if (n == "wall_friction") order.push_back({n, "wall-friction.friction_coefficient"});
      if (n == "kn_N_m" || n == "youngs_modulus_Pa")
        order.push_back({n, "compression.bulk_stiffness_full_size_N_m"});
      if (n == "rolling_friction" && d.find("roll-off.angle_deg"))
        order.push_back({n, "roll-off.angle_deg"});
    }
    try {
      nlohmann::json j;
      dem::CalibrationResult result;
      std::vector<dem::LabRun> runs;
      if (a->method != "joint") {
        result = dem::calibrate_stepwise(lib, d, start, order, o);
        runs = result.runs;
        start = result.final;
        j["stepwise"] = tables_json(result);
        if (!a->json) print_tables(result);
      }
      if (a->method != "stepwise") {
        std::vector<dem::FreeParameter> fp;
        std::vector<std::string> fit;
        for (const auto& [n, k] : order) fp.push_back(dem::free_parameter(n)), fit.push_back(k);
        dem::CalibrationResult joint = dem::calibrate_joint(lib, d, start, fp, fit, o, runs);
        j["joint"] = tables_json(joint);
        if (!a->json) print_tables(joint);
        result = joint;
      }
      clumplib::atomic_write(a->out, properties_json(result.final).dump(1) + "\n");
      if (a->json) std::cout << j.dump() << "\n";
    } catch (const dem::DemError& e) {
      print_error(a->measured, e.what(), e.hint());
      return kExitBadInput;
    }
    return kExitOk;
  };
}

}  // namespace rockclump_cli
