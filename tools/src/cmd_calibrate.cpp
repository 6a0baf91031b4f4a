// rockclump calibrate --measured M --library LIB [--particles N] [--seeds K] [--method M]
//   [--extend NAME] [--json] -o PROPS.json: calibrates microproperties to measured data, the
// study's way (one at a time), jointly on a surrogate, or both (docs/calibration.md); prints the
// study's Tables 2 and 3 for this run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "calibration_jobs.h"
#include "cli_common.h"
#include "clumplib/atomic_write.h"
#include "commands.h"
#include "dem/calibrate.h"
#include "dem/dem_error.h"
#include "dem/diagnose.h"
#include "library_builder.h"
#include "measured_io.h"

namespace rockclump_cli {

Runner add_calibrate(CLI::App& app) {
  struct Args {
    std::string measured, library, out, method = "both", extend;
    int particles = -1, seeds = 1, jobs = 2, rounds = 3;
    bool json = false, no_size_correction = false, surrogate_bend = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("calibrate", "Calibrate microproperties to measured data");
  c->add_option("--measured", a->measured, "measured-data file (docs/calibration.md)")->required();
  c->add_option("--library", a->library, "clump library")->required();
  c->add_option("--particles", a->particles,
                "clumps per test (default: the file's setup.particles, else 60)")
      ->check(CLI::Range(0, 1000000));
  c->add_option("--seeds", a->seeds, "insertion seeds per lab run (default 1)");
  c->add_option("--jobs", a->jobs, "tests run side by side (default 2)");
  c->add_option("--rounds", a->rounds, "passes (stepwise) and verified optima (joint); default 3");
  c->add_option("--method", a->method, "stepwise, joint or both (default: joint from stepwise)")
      ->check(CLI::IsMember({"stepwise", "joint", "both"}));
  c->add_option("--extend", a->extend, "calibrate the baseline with this extension applied");
  c->add_flag("--no-size-correction", a->no_size_correction,
              "do not correct the reduced box's bulk density to the measured data's size");
  c->add_flag(
      "--surrogate-bend", a->surrogate_bend,
      "the joint fit's surrogate bends along mu_r (off: it scored worse, docs/calibration.md)");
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
    o.surrogate_bend = a->surrogate_bend;
    o.lab.progress = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };
    const dem::Extension* ext = nullptr;
    if (!a->extend.empty()) {
      ext = dem::find_extension(a->extend);
      std::string names;
      for (const auto& e : dem::extension_registry())
        names += (names.empty() ? "" : ", ") + std::string(e.name);
      if (!ext) return print_error("--extend", "unknown extension '" + a->extend + "'", names), 2;
    }
    if (!output_file_ready(a->out)) return kExitBadInput;
    try {
      const nlohmann::json sc =
          apply_size_correction(lib, d, file_particles, o.lab, !a->no_size_correction);
      CalibrationOutcome result = calibrate_measured(lib, d, a->method, ext, o);
      result.tables["size_correction"] = sc;
      if (!a->json) {
        if (a->method != "joint") print_tables(result.stepwise);
        if (a->method != "stepwise") print_tables(result.final);
      }
      const nlohmann::json& j = result.tables;
      clumplib::atomic_write(a->out, properties_json(result.final.final).dump(1) + "\n");
      if (a->json) std::cout << j.dump() << "\n";
    } catch (const dem::DemError& e) {
      print_error(a->measured, e.what(), e.hint());
      return kExitBadInput;
    }
    return kExitOk;
  };
}

}  // namespace rockclump_cli
