// rockclump diagnose --measured M --library LIB [--particles N] [--seeds K] [--noise-seeds K]
//   [--candidates a,b] [--jobs J] [--json] [-o FILE]: calibrates the study's baseline model,
// shows what it gets wrong, names the cause among the candidate extensions and measures the
// gain (docs/calibration.md).
#include <cstdio>
#include <iostream>
#include <memory>

#include "calibration_jobs.h"
#include "cli_common.h"
#include "clumplib/atomic_write.h"
#include "commands.h"
#include "dem/dem_error.h"
#include "dem/diagnose.h"
#include "library_builder.h"
#include "measured_io.h"

namespace rockclump_cli {

Runner add_diagnose(CLI::App& app) {
  struct Args {
    std::string measured, library, out;
    int particles = -1, seeds = 1, noise_seeds = 3, jobs = 2;
    std::vector<std::string> candidates;
    bool json = false, no_size_correction = false, surrogate_bend = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c =
      app.add_subcommand("diagnose", "Find what the calibrated model gets wrong, and why");
  c->add_option("--measured", a->measured, "measured-data file (docs/calibration.md)")->required();
  c->add_option("--library", a->library, "clump library")->required();
  c->add_option("--particles", a->particles,
                "clumps per test (default: the file's setup.particles, else 60)")
      ->check(CLI::Range(0, 1000000));
  c->add_option("--seeds", a->seeds, "insertion seeds per lab run (default 1)");
  c->add_option("--noise-seeds", a->noise_seeds, "seeds of the noise estimate (default 3)");
  c->add_option("--candidates", a->candidates, "extensions to try (default: all)")->delimiter(',');
  c->add_option("--jobs", a->jobs, "tests run side by side (default 2)");
  c->add_flag("--no-size-correction", a->no_size_correction,
              "do not correct the reduced box's bulk density to the measured data's size");
  c->add_flag(
      "--surrogate-bend", a->surrogate_bend,
      "the joint fit's surrogate bends along mu_r (off: it scored worse, docs/calibration.md)");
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
    o.surrogate_bend = a->surrogate_bend;
    o.lab.progress = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };
    if (!a->out.empty() && !output_file_ready(a->out)) return kExitBadInput;
    try {
      const nlohmann::json sc =
          apply_size_correction(lib, d, file_particles, o.lab, !a->no_size_correction);
      const dem::Diagnosis dg = dem::diagnose(lib, d, o);
      nlohmann::json j = diagnosis_json(dg);
      j["size_correction"] = sc;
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
